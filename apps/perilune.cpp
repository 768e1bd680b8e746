// perilune: the command line (docs/reference/command-line.md). main() only dispatches: each
// subcommand is one file (apps/*_command.cpp, apps/command.hpp) that parses its options and
// calls one library function; apps/exit_status.hpp maps what it throws to the exit status
// (0 all samples ended normally; 2 usage, campaign-file or data error, nothing written; 3 at
// least one sample failed, the rest kept; 4 a failed write; 130 interrupted; 1 anything else).
#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <vector>

#include "apps/command.hpp"
#include "apps/exit_status.hpp"
#include "io/write_error.hpp"

namespace {

std::atomic<bool> g_stop{false};

}  // namespace

int main(int argc, char** argv) {
  using namespace perilune::apps;
  perilune::io::skip_hdf5_exit_handler();  // first: before any HDF5 call
  CLI::App app{"Perilune: Monte Carlo campaigns for low lunar orbits"};
  app.set_version_flag("--version", PERILUNE_VERSION);
  app.require_subcommand(1);
  install_stop_flag(&g_stop);
  const CommandContext ctx{&argc, &argv, &g_stop, perilune_on_signal};
  const std::vector<Subcommand> commands = {
      add_run_command(app, ctx),        add_validate_command(app, ctx), add_tune_command(app, ctx),
      add_bench_command(app, ctx),      add_merge_command(app, ctx),    add_columns_command(app, ctx),
      add_equilibria_command(app, ctx), add_periodic_command(app, ctx), add_frozen_command(app, ctx),
      add_summary_command(app, ctx),    add_keys_command(app, ctx)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  // run and tune stop cleanly on the flag; every other command ends at once (apps/command.hpp).
  for (const char* polls : {"run", "tune"})
    if (app.got_subcommand(polls)) stop_cleanly_on_signal();
  std::signal(SIGINT, perilune_on_signal);
  std::signal(SIGTERM, perilune_on_signal);
  // A file-size limit (ulimit -f) then fails the write with EFBIG, which is reported and
  // resumable like a full disk, instead of killing the process in the middle of a flush.
  std::signal(SIGXFSZ, SIG_IGN);
  for (const Subcommand& c : commands)
    if (*c.cli) return exit_status_of(c.run, argc, argv);
  return 2;  // unreachable: CLI11 requires one subcommand
}
