#include "campaigns/mpi_campaign.hpp"

// The C API only (Open MPI and MPICH would otherwise pull in the deprecated C++ bindings).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "io/byte_buffer.hpp"
#include "io/sample_row_codec.hpp"

namespace perilune::campaigns {
namespace {

enum Tag : int { kCampaign = 11, kReady = 12, kBatch = 13, kRows = 14, kStop = 15 };

using Clock = std::chrono::steady_clock;
// How long a cancelled rank 0 waits for batches in flight (their workers, cancelled too,
// return them as pending within a step). mpirun SIGKILLs the job 1 s after forwarding
// SIGINT/SIGTERM (Open MPI's odls_base_sigkill_timeout), so the file must be closed before.
constexpr auto kCancelGrace = std::chrono::milliseconds(600);

void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw std::runtime_error(std::string("MPI error in ") + what);
}

// Waits for a message from `source` (or any) with MPI_Iprobe and a short sleep, so that a
// waiting rank leaves its core to the ranks that fly. False when `give_up` says so first.
template <class GiveUp>
bool wait_message(int source, MPI_Status& st, GiveUp give_up) {
  for (;;) {
    int flag = 0;
    check(MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st), "MPI_Iprobe");
    if (flag) return true;
    if (give_up()) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

std::vector<char> receive_bytes(const MPI_Status& st) {
  int n = 0;
  check(MPI_Get_count(&st, MPI_BYTE, &n), "MPI_Get_count");
  std::vector<char> buf(static_cast<std::size_t>(n));
  check(MPI_Recv(buf.data(), n, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE), "MPI_Recv");
  return buf;
}

void send_bytes(const std::vector<char>& b, int dest, int tag) {
  check(MPI_Send(b.data(), static_cast<int>(b.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD), "MPI_Send");
}

}  // namespace

bool launched_by_mpi() {
  if (const char* s = std::getenv("PERILUNE_NO_MPI"); s && *s && std::string(s) != "0") return false;
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK"})
    if (const char* s = std::getenv(v); s && *s) return true;
  return false;
}

MpiSession::MpiSession(int* argc, char*** argv) {
  int provided = 0;
  check(MPI_Init_thread(argc, argv, MPI_THREAD_SERIALIZED, &provided), "MPI_Init_thread");
  if (provided < MPI_THREAD_SERIALIZED) throw std::runtime_error("this MPI library does not provide MPI_THREAD_SERIALIZED");
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() { MPI_Finalize(); }

void mpi_announce_campaign(const Campaign& c, int size) {
  io::ByteWriter p;
  p.put(std::int32_t{1});
  p.put_string(c.text);
  p.put_string(c.path.string());
  p.put(static_cast<std::uint64_t>(c.overrides.size()));
  for (const auto& o : c.overrides) {
    p.put(static_cast<std::uint64_t>(o.size()));
    for (const auto& [k, v] : o) {
      p.put(static_cast<std::uint64_t>(k));
      p.put(v);
    }
  }
  for (int w = 1; w < size; ++w) send_bytes(p.data(), w, kCampaign);
}

void mpi_announce_refusal(int size) {
  io::ByteWriter p;
  p.put(std::int32_t{0});
  for (int w = 1; w < size; ++w) send_bytes(p.data(), w, kCampaign);
}

MpiCampaignMessage mpi_receive_campaign(const std::atomic<bool>* cancel) {
  MpiCampaignMessage m;
  MPI_Status st;
  if (!wait_message(0, st, [&] { return cancel && cancel->load(); })) {
    m.exit_code = 130;
    return m;
  }
  const std::vector<char> b = receive_bytes(st);
  io::ByteReader u(b);
  m.go = u.get<std::int32_t>() != 0;
  if (!m.go) return m;  // refused: exit_code 0
  m.text = u.get_string();
  m.path = u.get_string();
  m.overrides.resize(u.get<std::uint64_t>());
  for (auto& o : m.overrides) {
    o.resize(u.get<std::uint64_t>());
    for (auto& [k, v] : o) {
      k = static_cast<std::size_t>(u.get<std::uint64_t>());
      v = u.get<double>();
    }
  }
  return m;
}

// One sample per worker thread, or more when samples are short: enough for ~50 ms of work per
// batch (so that message latency does not dominate), but at most a quarter of each worker's
// share of what is left (so that the last batches still balance).
std::size_t MpiDispatcher::next_batch_length(int to, std::size_t left) {
  const int workers = size_ - 1;
  const double threads_w = static_cast<double>(batch_size_[to]);
  std::size_t n = static_cast<std::size_t>(batch_size_[to]);
  if (mean_wall_.count(to) && mean_wall_[to] > 0) {
    const double want = threads_w * std::ceil(0.05 / mean_wall_[to]);
    const double cap = static_cast<double>(left) / (4.0 * workers);
    n = std::max(n, static_cast<std::size_t>(std::min(want, cap)));
  }
  return std::min(n, left);
}

void MpiDispatcher::run(const Campaign& c, const KindModels&, const std::vector<std::size_t>& todo, int,
                        const std::atomic<bool>* cancel, const std::function<void(io::SampleRow&&)>& deliver) {
  if (stopped_) throw std::logic_error("MpiDispatcher::run after the workers were stopped");
  if (!announced_) mpi_announce_campaign(c, size_);
  announced_ = true;
  std::size_t next = 0, delivered = 0;
  std::map<int, std::vector<std::size_t>> in_flight;
  // Workers idle since the last run (refinement levels call run again) get work first.
  std::map<int, double>& mean_wall = mean_wall_;  // seconds per sample of each worker's last batch
  std::deque<int>& idle = idle_;
  bool cancelling = false;
  Clock::time_point cancelled_at;
  // Time inside deliver is the writer's (a full queue blocks it): kept out of busy_.
  double in_deliver = 0.0;
  auto hand_over = [&](io::SampleRow&& r) {
    const auto t = Clock::now();
    deliver(std::move(r));
    in_deliver += std::chrono::duration<double>(Clock::now() - t).count();
    ++delivered;
  };
  auto pending = [&](std::size_t k) {
    io::SampleRow r;
    r.index = k;
    r.status = io::SampleStatus::kPending;
    hand_over(std::move(r));
  };
  auto busy_since = Clock::now();
  auto add_busy = [&] {
    busy_ += std::chrono::duration<double>(Clock::now() - busy_since).count() - in_deliver;
    in_deliver = 0.0;
  };
  // Hand out the next batches, longest expected cost first, to whoever is idle.
  auto hand_out = [&] {
    while (!cancelling && !idle.empty() && next < todo.size()) {
      const int to = idle.front();
      idle.pop_front();
      const std::size_t n = next_batch_length(to, todo.size() - next);
      std::vector<std::uint64_t> batch(todo.begin() + static_cast<std::ptrdiff_t>(next),
                                       todo.begin() + static_cast<std::ptrdiff_t>(next + n));
      next += n;
      in_flight[to] = {batch.begin(), batch.end()};
      check(MPI_Send(batch.data(), static_cast<int>(batch.size() * sizeof(std::uint64_t)), MPI_BYTE, to, kBatch, MPI_COMM_WORLD),
            "MPI_Send");
    }
  };
  while (delivered < todo.size()) {
    hand_out();  // workers left idle by an earlier run (refinement levels)
    if (!cancelling && cancel && cancel->load()) {
      cancelling = true;
      cancelled_at = Clock::now();
      for (; next < todo.size(); ++next) pending(todo[next]);  // never sent: pending at once
    }
    if (cancelling && Clock::now() - cancelled_at > kCancelGrace) break;
    MPI_Status st;
    const bool got = wait_message(MPI_ANY_SOURCE, st, [&] {
      return (cancel && cancel->load() && !cancelling) || (cancelling && Clock::now() - cancelled_at > kCancelGrace);
    });
    if (!got) continue;
    busy_since = Clock::now();
    const std::vector<char> b = receive_bytes(st);
    ++messages_;
    bytes_ += b.size();
    const int w = st.MPI_SOURCE;
    if (st.MPI_TAG == kReady) {
      io::ByteReader u(b);
      batch_size_[w] = std::max(1, static_cast<int>(u.get<std::int32_t>()));
    } else if (st.MPI_TAG == kRows) {
      double wall = 0.0;
      std::size_t n_rows = 0;
      for (io::SampleRow& r : io::decode_rows(b)) {
        wall += r.wall_seconds;
        ++n_rows;
        hand_over(std::move(r));
      }
      if (n_rows > 0) mean_wall[w] = wall / static_cast<double>(n_rows);
      in_flight.erase(w);
    }
    idle.push_back(w);
    hand_out();
    add_busy();
  }
  // Batches that never came back (cancelled and out of time): pending.
  const bool abandoned = !in_flight.empty();
  for (auto& [w, ks] : in_flight)
    for (std::size_t k : ks) pending(k);
  // Cancelled: everyone stops now. Otherwise the workers wait for the next run (a refinement
  // level) or for stop().
  if (cancelling || abandoned) stop(abandoned);
}

void MpiDispatcher::stop(bool rows_in_flight) {
  if (stopped_ || !announced_) return;
  stopped_ = true;
  // If rows are still on their way, drain them so no worker blocks in a send.
  for (int w = 1; w < size_; ++w) check(MPI_Send(nullptr, 0, MPI_BYTE, w, kStop, MPI_COMM_WORLD), "MPI_Send");
  const auto drain_until = Clock::now() + std::chrono::milliseconds(rows_in_flight ? 200 : 0);
  MPI_Status st;
  while (wait_message(MPI_ANY_SOURCE, st, [&] { return Clock::now() > drain_until; })) receive_bytes(st);
}

MpiDispatcher::~MpiDispatcher() {
  try {
    stop(false);
  } catch (...) {
  }
}

int serve_mpi_worker(const Campaign& c, const KindModels& m, int threads, const std::atomic<bool>* cancel) {
  {
    io::ByteWriter p;
    p.put(static_cast<std::int32_t>(threads));
    send_bytes(p.data(), 0, kReady);
  }
  ThreadExecutor executor;
  const auto cancelled = [&] { return cancel && cancel->load(); };
  for (;;) {
    MPI_Status st;
    // Cancelled: keep listening for rank 0's stop (it closes the file first), 10 s at most.
    const Clock::time_point limit = Clock::now() + std::chrono::seconds(10);
    if (!wait_message(0, st, [&] { return cancelled() && Clock::now() > limit; })) return 130;
    const std::vector<char> b = receive_bytes(st);
    if (st.MPI_TAG == kStop) return cancelled() ? 130 : 0;
    if (st.MPI_TAG != kBatch) continue;
    std::vector<std::size_t> batch(b.size() / sizeof(std::uint64_t));
    for (std::size_t k = 0; k < batch.size(); ++k) {
      std::uint64_t v;
      std::memcpy(&v, b.data() + k * sizeof v, sizeof v);
      batch[k] = static_cast<std::size_t>(v);
    }
    std::mutex mu;
    std::vector<io::SampleRow> rows;
    executor.run(c, m, batch, threads, cancel, [&](io::SampleRow&& r) {
      std::lock_guard<std::mutex> lock(mu);
      rows.push_back(std::move(r));
    });
    send_bytes(io::encode_rows(rows), 0, kRows);
  }
}

}  // namespace perilune::campaigns
