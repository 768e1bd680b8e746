#pragma once
// Campaigns across processes with MPI (Open MPI; built when CMake finds MPI, PERILUNE_MPI).
//
//   mpirun -n N perilune run CAMPAIGN.toml --out F.h5 [--threads T]
//
// Rank 0 does what a threaded run does - checks, models, prepare (tuning, frozen seeding),
// the results file, checkpoints, progress, resume, statistics - except flying: its
// MpiDispatcher (a SampleExecutor) hands the samples, longest expected cost first, in batches
// of one per worker thread (more when samples prove shorter than ~50 ms, at most a quarter of a
// worker's share of what is left) to whichever worker asks, and delivers the rows they return
// to the writer. Ranks 1..N-1 wait for the campaign (its text and rank 0's per-sample overrides, so
// they fly exactly what rank 0 prepared), build their models (from the surrogate cache rank 0
// has filled, when the file system is shared), then fly batch after batch on T TBB threads.
// A row depends only on its sample's inputs, so the file equals a threaded run's bit for bit.
//
// Messages (point to point, polled with MPI_Iprobe so that no rank spins while another works):
//   0 -> w  kCampaign: go flag, exit code, campaign text and path, overrides
//   w -> 0  kReady:    the worker's thread count (its batch size)
//   0 -> w  kBatch:    sample indices (u64)
//   w -> 0  kRows:     the batch's rows (io/sample_row_codec.hpp); also asks for the next batch
//   0 -> w  kStop:     no more work
// Cancel (SIGINT/SIGTERM, which mpirun forwards): rank 0 stops handing out batches, marks the
// samples never sent as pending, waits up to 0.6 s for batches in flight (the workers, cancelled
// too, return them as pending), writes and closes the file - within the 1 s mpirun grants
// before its SIGKILL - and a later --resume completes it.
// A worker that dies makes mpirun abort the job: rank 0 is signalled and closes the file the
// same way (consistent up to its last checkpoint, every 2 s).
#include <atomic>
#include <deque>
#include <map>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "campaigns/campaign_runner.hpp"

namespace perilune::campaigns {

// True when this process was started by mpirun/srun (Open MPI, PMIx or PMI environment) and
// PERILUNE_NO_MPI is not set (a launcher that starts independent shard runs sets it).
bool launched_by_mpi();

// MPI_Init_thread (MPI_THREAD_SERIALIZED: only the dispatcher thread calls MPI on rank 0) and
// MPI_Finalize.
class MpiSession {
 public:
  MpiSession(int* argc, char*** argv);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  int rank_ = 0, size_ = 1;
};

// What rank 0 tells the workers before any sample is flown.
struct MpiCampaignMessage {
  bool go = false;
  // When !go, this worker's status: 0 when rank 0 refused the run (rank 0 reports it and sets the
  // job's status: a worker's non-zero exit would make mpirun abort rank 0 before its message is
  // out), 130 when the worker was interrupted while waiting.
  int exit_code = 0;
  std::string text, path;
  std::vector<std::vector<std::pair<std::size_t, double>>> overrides;
};
// Rank 0: start the workers on c (as prepared), or release them from a run it refused.
void mpi_announce_campaign(const Campaign& c, int size);
void mpi_announce_refusal(int size);
// Ranks > 0: wait for rank 0's announcement (polling; a cancel returns !go with code 130).
MpiCampaignMessage mpi_receive_campaign(const std::atomic<bool>* cancel);

// Rank 0's executor. run() first announces the campaign to the workers (so a run_campaign
// refusal - a held lock, a resume of another campaign - happens before any worker starts and
// the start guard releases them), then dispatches. Counters for docs/performance.md.
class MpiDispatcher final : public SampleExecutor {
 public:
  explicit MpiDispatcher(int size) : size_(size) {}
  ~MpiDispatcher() override;  // stop() if not yet
  MpiDispatcher(const MpiDispatcher&) = delete;
  MpiDispatcher& operator=(const MpiDispatcher&) = delete;
  bool announced() const { return announced_; }
  // run() may be called again (grid refinement flies level by level); the workers stay
  // until stop() (or a cancelled run) tells them to exit.
  void stop(bool rows_in_flight = false);
  void run(const Campaign& c, const KindModels& m, const std::vector<std::size_t>& todo, int threads,
           const std::atomic<bool>* cancel, const std::function<void(io::SampleRow&&)>& deliver) override;
  std::uint64_t messages_received() const { return messages_; }
  std::uint64_t bytes_received() const { return bytes_; }
  // Receiving, decoding and sending batches; not the writer's time (RunSummary::writer_seconds).
  double busy_seconds() const { return busy_; }

 private:
  std::size_t next_batch_length(int worker, std::size_t left);
  int size_;
  bool announced_ = false, stopped_ = false;
  std::map<int, int> batch_size_;   // threads of each worker (its ready message)
  std::map<int, double> mean_wall_;  // seconds per sample of each worker's last batch
  std::deque<int> idle_;
  std::uint64_t messages_ = 0, bytes_ = 0;
  double busy_ = 0.0;
};

// Ranks > 0: fly batches until rank 0 says stop. Returns the process exit code (0, or 130
// when cancelled).
int serve_mpi_worker(const Campaign& c, const KindModels& m, int threads, const std::atomic<bool>* cancel);

}  // namespace perilune::campaigns
