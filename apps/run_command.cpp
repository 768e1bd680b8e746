// perilune run CAMPAIGN [--out F] [--threads N] [--overwrite | --resume] [--checkpoint-seconds S]
//              [--shard K/N] [--data-dir D] [--progress MODE]
// Under mpirun/srun one rank of an MPI campaign: rank 0 runs the pipeline, the others fly.
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>

#include "apps/command.hpp"
#include "campaigns/run_pipeline.hpp"
#include "kinds/registry.hpp"
#ifdef PERILUNE_MPI
#include "campaigns/mpi_campaign.hpp"
#endif

namespace perilune::apps {

namespace {

struct RunArgs {
  std::string campaign, out, data_dir, progress = "auto", shard;
  int threads = 0;
  bool overwrite = false, resume = false;
  double checkpoint_seconds = 2.0;
};

int run(const RunArgs& a, const CommandContext& ctx) {
  campaigns::PipelineOptions o;
#ifdef PERILUNE_MPI
  std::unique_ptr<campaigns::MpiSession> mpi;  // outlives the pipeline
  if (campaigns::launched_by_mpi()) {
    mpi = std::make_unique<campaigns::MpiSession>(ctx.argc, ctx.argv);
    if (mpi->rank() > 0) {
      try {
        return campaigns::run_mpi_worker(data_path(a.data_dir), a.threads, ctx.stop, kinds::registry());
      } catch (const std::exception& e) {
        std::cerr << "error (rank " << mpi->rank() << "): " << e.what() << "\n";
        return 1;
      }
    }
    if (mpi->size() > 1) o.mpi = mpi.get();
  }
#endif
  report_setup_on_stderr(a.progress, ctx);
  o.campaign = a.campaign;
  o.kinds = &kinds::registry();
  o.data = data_path(a.data_dir);
  o.run.out = a.out;
  o.run.threads = a.threads;
  o.run.overwrite = a.overwrite;
  o.run.resume = a.resume;
  if (!a.shard.empty()) {
    std::sscanf(a.shard.c_str(), "%d/%d", &o.run.shard_index, &o.run.shard_count);
    o.run.shard_index -= 1;
  }
  o.run.cancel = ctx.stop;
  o.run.progress = progress_mode(a.progress);
  o.run.checkpoint_seconds = a.checkpoint_seconds;
  o.before_samples = [h = ctx.on_signal] {
    std::signal(SIGINT, h);
    std::signal(SIGTERM, h);
  };
  return campaigns::run_pipeline(o, std::cout, std::cerr);
}

}  // namespace

Subcommand add_run_command(CLI::App& app, const CommandContext& ctx) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("run", "run a campaign and write its results file");
  cmd->add_option("campaign", a->campaign, "campaign file (TOML)")->required();
  cmd->add_option("--out", a->out, "results file (default: results/<campaign name>.h5)");
  add_threads_option(cmd, a->threads);
  auto* ow = cmd->add_flag("--overwrite", a->overwrite, "replace an existing results file");
  cmd->add_flag("--resume", a->resume, "continue an interrupted run of the same campaign (hash must match)")->excludes(ow);
  cmd->add_option("--checkpoint-seconds", a->checkpoint_seconds,
                  "at most this long between checkpoints (what a crash can lose; default 2, 0: after every sample)")
      ->check(CLI::Range(0.0, 86400.0));
  cmd->add_option("--shard", a->shard, "run shard K of N (1-based K), a cost-balanced 1/N of the samples")
      ->check([](const std::string& v) {
        int k = 0, n = 0;
        char c = 0;
        return std::sscanf(v.c_str(), "%d/%d%c", &k, &n, &c) == 2 && n >= 1 && k >= 1 && k <= n
                   ? std::string()
                   : std::string("expected K/N with 1 <= K <= N, e.g. 2/8");
      });
  add_data_dir_option(cmd, a->data_dir);
  add_progress_option(cmd, a->progress);
  return {cmd, [a, ctx] { return run(*a, ctx); }};
}

}  // namespace perilune::apps
