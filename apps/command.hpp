#pragma once
// One subcommand of `perilune`: add_<name>_command registers its options on the CLI app and
// returns what runs it (the options live in the closure). main() only dispatches to the one
// the user chose; apps/exit_status.hpp turns what it throws into the exit status.
#include <CLI/CLI.hpp>

#include <atomic>
#include <functional>
#include <string>

#include "campaigns/progress.hpp"
#include "io/data_path.hpp"

namespace perilune::apps {

struct CommandContext {
  int* argc = nullptr;          // MPI_Init may consume arguments
  char*** argv = nullptr;
  std::atomic<bool>* stop = nullptr;  // set by SIGINT/SIGTERM
  void (*on_signal)(int) = nullptr;   // the handler main installed (re-installed before samples)
};

struct Subcommand {
  CLI::App* cli = nullptr;
  std::function<int()> run;
};

// SIGINT/SIGTERM: `perilune run` and `perilune tune` watch CommandContext::stop and stop
// cleanly (the file closed, resumable). Every other command ends at once with status 130 from
// the signal handler, removing the output it was writing, if any (merge): so a command stuck in
// a read of a damaged file, or any long step, ends within a second.
void install_stop_flag(std::atomic<bool>* stop);              // the flag the handler sets
void stop_cleanly_on_signal();                                 // call before a command that polls stop
void remove_on_interrupt(const std::string& partial_output);   // what an interrupted command leaves

// Options several subcommands share, with the same wording everywhere.
void add_data_dir_option(CLI::App* cmd, std::string& dir);
void add_threads_option(CLI::App* cmd, int& threads);
void add_progress_option(CLI::App* cmd, std::string& progress);
io::DataPath data_path(const std::string& dir);
campaigns::ProgressMode progress_mode(const std::string& progress);
// Long steps before and after the samples (surrogate build, tuning, merge) report on stderr in
// the samples' style and stop on SIGINT/SIGTERM.
void report_setup_on_stderr(const std::string& progress, const CommandContext& ctx);

Subcommand add_run_command(CLI::App& app, const CommandContext& ctx);
Subcommand add_validate_command(CLI::App& app, const CommandContext& ctx);
Subcommand add_tune_command(CLI::App& app, const CommandContext& ctx);
Subcommand add_bench_command(CLI::App& app, const CommandContext& ctx);
Subcommand add_merge_command(CLI::App& app, const CommandContext& ctx);
Subcommand add_columns_command(CLI::App& app, const CommandContext& ctx);
Subcommand add_keys_command(CLI::App& app, const CommandContext& ctx);
Subcommand add_equilibria_command(CLI::App& app, const CommandContext& ctx);
Subcommand add_periodic_command(CLI::App& app, const CommandContext& ctx);
Subcommand add_frozen_command(CLI::App& app, const CommandContext& ctx);
Subcommand add_summary_command(CLI::App& app, const CommandContext& ctx);

}  // namespace perilune::apps

// The SIGINT/SIGTERM handler main installs (async-signal-safe: an atomic store, unlink, _exit).
extern "C" void perilune_on_signal(int);
