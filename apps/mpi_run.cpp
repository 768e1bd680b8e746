#include "apps/mpi_run.hpp"

#ifdef PERILUNE_MPI
#include <iomanip>
#include <sstream>

#include "kinds/registry.hpp"
#include "campaigns/campaign.hpp"
#include "campaigns/campaign_runner.hpp"
#include "campaigns/mission_kind.hpp"

namespace perilune::apps {

int run_mpi_worker(const io::DataPath& data, int threads, const std::atomic<bool>* cancel) {
  const campaigns::MpiCampaignMessage msg = campaigns::mpi_receive_campaign(cancel);
  if (!msg.go) return msg.exit_code;
  campaigns::Campaign c = kinds::parse_campaign(msg.text, msg.path);
  c.overrides = msg.overrides;  // what rank 0's prepare (tuning, frozen seeding) decided
  const auto models = c.kind->build_models(c, data, true);
  return campaigns::serve_mpi_worker(c, *models, threads > 0 ? threads : campaigns::available_cpus(), cancel);
}

MpiStartGuard::~MpiStartGuard() {
  if (s_ && s_->size() > 1 && !(d_ && d_->announced())) campaigns::mpi_announce_failure(2, s_->size());
}

void print_dispatcher_stats(const campaigns::MpiDispatcher& d, const campaigns::RunSummary& s, int size, std::ostream& out) {
  const double n = s.n_run > 0 ? static_cast<double>(s.n_run) : 1.0;
  // Composed first and written at once: std::cerr writes each piece separately, and mpirun
  // forwards stdout and stderr on their own, so stdout could land inside the line (seen in CI).
  std::ostringstream line;
  line << "mpi: " << size - 1 << " worker rank(s); coordinator received " << d.messages_received() << " messages, "
      << d.bytes_received() << " bytes (" << std::fixed << std::setprecision(0) << static_cast<double>(d.bytes_received()) / n
      << " per sample), dispatch " << std::setprecision(3) << d.busy_seconds() << " s (" << std::setprecision(1)
      << 1e6 * d.busy_seconds() / n << " us per sample), writer " << std::setprecision(3) << s.writer_seconds << " s ("
      << std::setprecision(1) << 1e6 * s.writer_seconds / n << " us per sample)\n";
  out << line.str() << std::flush;
}

}  // namespace perilune::apps
#endif
