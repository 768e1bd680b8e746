#pragma once
// The command line's side of MPI campaigns (campaigns/mpi_campaign.hpp): the workers' whole
// run, and rank 0's promise to tell them whether to start. Without PERILUNE_MPI these are
// not compiled and `perilune run` is the threaded run only.
#ifdef PERILUNE_MPI
#include <atomic>
#include <ostream>

#include "campaigns/campaign_runner.hpp"
#include "campaigns/mpi_campaign.hpp"
#include "io/data_path.hpp"

namespace perilune::apps {

// Ranks > 0 of `mpirun -n N perilune run ...`: wait for rank 0's campaign, build the models,
// fly batches. Returns the exit status (rank 0's when it failed before starting).
int run_mpi_worker(const io::DataPath& data, int threads, const std::atomic<bool>* cancel);

// Rank 0: unless the dispatcher announced the campaign (it does when run_campaign starts it),
// the destructor tells the workers to exit with status 2 (a campaign error, an existing output
// file, a held lock, ...), so that no worker waits forever.
class MpiStartGuard {
 public:
  explicit MpiStartGuard(const campaigns::MpiSession* s) : s_(s) {}
  ~MpiStartGuard();
  void watch(const campaigns::MpiDispatcher* d) { d_ = d; }

 private:
  const campaigns::MpiSession* s_;
  const campaigns::MpiDispatcher* d_ = nullptr;
};

// One line on the coordinator's work (for docs/performance.md's measurements).
void print_dispatcher_stats(const campaigns::MpiDispatcher& d, const campaigns::RunSummary& s, int size, std::ostream& out);

}  // namespace perilune::apps
#endif
