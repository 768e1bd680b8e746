// perilune: the command line (../shared/spec/interface.md). Exit status: 0 all samples ended
// normally; 2 usage, campaign-file or data error (nothing written); 3 at least one sample
// failed (the rest are kept); 1 anything else.
#include <CLI/CLI.hpp>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <iomanip>
#include <fstream>
#include <iostream>
#include <sstream>
#include <unistd.h>

#include "apps/bench_command.hpp"
#include "apps/columns_printer.hpp"
#include "apps/cr3bp_commands.hpp"
#include "apps/frozen_command.hpp"
#include "apps/mpi_run.hpp"
#include "apps/summary_printer.hpp"
#include "kinds/registry.hpp"
#include "campaigns/campaign.hpp"
#include "campaigns/campaign_runner.hpp"
#include "models/gravity_surrogate.hpp"
#include "campaigns/mission_kind.hpp"
#include "io/data_path.hpp"
#include "io/gravity_readers.hpp"
#include "io/row_journal.hpp"
#include "kinds/lunar/lunar_kind.hpp"
#include "kinds/lunar/tuning.hpp"

namespace fs = std::filesystem;
using namespace perilune;

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

// Usage, campaign-file and data errors: one message, exit status 2, nothing written.
int input_error(const std::exception& e) {
  std::cerr << "error: " << e.what() << "\n";
  return 2;
}

// Exit status of a failed write (disk full, quota, file-size limit, I/O error): what was
// computed is kept, and the message says how to go on.
constexpr int kWriteFailed = 4;

// The command line again, without --overwrite and with --resume (a run), for the message.
std::string command_again(int argc, char** argv, bool resume) {
  std::string cmd;
  bool has_resume = false;
  for (int k = 0; k < argc; ++k) {
    const std::string a = argv[k];
    if (resume && a == "--overwrite") continue;
    has_resume |= a == "--resume";
    const bool quote = a.find_first_of(" \t'\"$") != std::string::npos;
    cmd += (cmd.empty() ? "" : " ") + (quote ? "'" + a + "'" : a);
  }
  if (resume && !has_resume) cmd += " --resume";
  return cmd;
}

int write_failure(const campaigns::RunWriteFailure& f, int argc, char** argv) {
  using Stage = campaigns::RunWriteFailure::Stage;
  std::ostringstream msg;  // written at once (under mpirun, stdout could land inside it otherwise)
  msg << "error: " << f.error.what() << "\n";
  const int err = f.error.os_error();
  const std::string remedy = err == EFBIG    ? "Raise the file-size limit (ulimit -f) or write to another file system"
                             : err == EDQUOT ? "Free space within your quota"
                             : err == EIO    ? "Check the device (an I/O error), or write elsewhere"
                             : err == 0      ? "Check that no other program holds the file and that its file system is writable"
                                             : "Free space";
  if (f.stage == Stage::kMerge) {
    msg << "the half-written " << f.results.string() << " was removed; the shard files are untouched.\n"
        << remedy << ", then run the merge again: " << command_again(argc, argv, false) << "\n";
  } else {
    msg << f.safe_rows << " of " << f.n_samples << " samples are safely stored in " << f.results.string()
        << " and its journal " << io::journal_path(f.results).string()
        << (f.safe_rows < f.n_samples ? "; the others are pending (nothing else was lost).\n"
                                      : "; none needs to be flown again.\n")
        << remedy << ", then continue with: " << command_again(argc, argv, true) << "\n";
  }
  std::cerr << msg.str() << std::flush;
  return kWriteFailed;
}

io::DataPath data_path(const std::string& dir) {
  return dir.empty() ? io::DataPath() : io::DataPath(fs::path(dir));
}

// The kind's estimate of each sample's CPU time, summed (validate).
void print_estimate(const campaigns::Campaign& c, std::ostream& out) {
  double core_seconds = 0.0;
  for (std::size_t k = 0; k < c.sample_count(); ++k) core_seconds += c.kind->core_seconds(c, c.sample(k));
  const int cpus = campaigns::available_cpus();
  out << "samples: " << c.sample_count() << "\n"
      << "estimated cost (upper bound, every sample flown to max_days, weight tuning included): " << std::fixed << std::setprecision(0)
      << core_seconds << " core-seconds, about " << std::setprecision(1) << core_seconds / cpus / 60.0
      << " minutes on " << cpus << " CPU(s)\n";
}

// --threads: 0 (every CPU) up to a bound no machine reaches; a negative count is refused
// with the valid range, not CLI11's 300-digit upper limit of a plain non-negative check.
const CLI::Range kThreadRange(0, 4096);

}  // namespace

int main(int argc, char** argv) {
  io::skip_hdf5_exit_handler();  // first: before any HDF5 call
  CLI::App app{"Perilune: Monte Carlo campaigns for low lunar orbits"};
  app.set_version_flag("--version", PERILUNE_VERSION);
  app.require_subcommand(1);

  std::string campaign_file, out_file, data_dir, progress = "auto", summary_file, shard;
  std::vector<std::string> shard_files;
  int threads = 0;
  bool overwrite = false, resume = false;

  CLI::App* run = app.add_subcommand("run", "run a campaign and write its results file");
  run->add_option("campaign", campaign_file, "campaign file (TOML)")->required();
  run->add_option("--out", out_file, "results file (default: results/<campaign name>.h5)");
  run->add_option("--threads", threads, "worker threads (default: every CPU this process may use)")->check(kThreadRange);
  auto* ow = run->add_flag("--overwrite", overwrite, "replace an existing results file");
  run->add_flag("--resume", resume, "continue an interrupted run of the same campaign (hash must match)")->excludes(ow);
  double checkpoint_seconds = 2.0;
  run->add_option("--checkpoint-seconds", checkpoint_seconds,
                  "at most this long between checkpoints (what a crash can lose; default 2, 0: after every sample)")
      ->check(CLI::Range(0.0, 86400.0));
  run->add_option("--shard", shard, "run shard K of N (1-based K), a cost-balanced 1/N of the samples")
      ->check([](const std::string& v) {
        int k = 0, n = 0;
        char c = 0;
        return std::sscanf(v.c_str(), "%d/%d%c", &k, &n, &c) == 2 && n >= 1 && k >= 1 && k <= n
                   ? std::string()
                   : std::string("expected K/N with 1 <= K <= N, e.g. 2/8");
      });
  run->add_option("--data-dir", data_dir, "directory searched first for data files");
  run->add_option("--progress", progress, "progress display")->check(CLI::IsMember({"auto", "bar", "log", "none"}));

  CLI::App* validate = app.add_subcommand("validate", "parse and check a campaign; print sample count and cost estimate");
  validate->add_option("campaign", campaign_file, "campaign file (TOML)")->required();
  validate->add_option("--data-dir", data_dir, "directory searched first for data files");

  std::string tuned_out;
  CLI::App* tune = app.add_subcommand("tune", "tune the liu2022 weights of a one-orbit campaign; print them and write a campaign with them");
  tune->add_option("campaign", campaign_file, "campaign file with [control] weights = \"optimize\"")->required();
  tune->add_option("--out", tuned_out, "campaign file to write (default: <campaign>-tuned.toml)");
  tune->add_option("--threads", threads, "worker threads (default: every CPU this process may use)")->check(kThreadRange);
  tune->add_option("--data-dir", data_dir, "directory searched first for data files");
  tune->add_option("--progress", progress, "progress display")->check(CLI::IsMember({"auto", "bar", "log", "none"}));

  bool quick = false;
  std::string json_file;
  CLI::App* bench = app.add_subcommand("bench", "measure this machine's throughput (gravity vs GeographicLib, days per core-second, parallel efficiency)");
  bench->add_flag("--quick", quick, "a short run (about a minute)");
  bench->add_option("--json", json_file, "also write the figures as JSON");
  bench->add_option("--data-dir", data_dir, "directory searched first for data files");

  CLI::App* merge = app.add_subcommand("merge", "merge shard results files into one");
  merge->add_option("out", out_file, "merged results file")->required();
  merge->add_option("shards", shard_files, "shard files")->required()->check(CLI::ExistingFile);
  merge->add_flag("--overwrite", overwrite, "replace an existing output");
  merge->add_option("--progress", progress, "progress display")->check(CLI::IsMember({"auto", "bar", "log", "none"}));

  std::string kind_name;
  CLI::App* columns = app.add_subcommand("columns", "print a mission kind's result columns, trajectory variables and stop events (Markdown)");
  auto* columns_file = columns->add_option("campaign", campaign_file, "campaign file whose kind (and histogram) to describe");
  columns->add_option("--kind", kind_name, "a kind by name instead (default layout)")->excludes(columns_file);

  apps::EquilibriaOptions eq;
  CLI::App* equilibria = app.add_subcommand("equilibria", "cr3bp: equilibria with thrust, gateway Jacobi values, and the angles where gateways open");
  equilibria->add_option("--mu", eq.mu, "mass ratio (default the study's 0.0121550991)")->check(CLI::Range(1e-9, 0.5));
  equilibria->add_option("--a-lt", eq.a_lt, "thrust acceleration, DU/TU^2 (default 0.07)")->check(CLI::Range(0.0, 10.0));
  equilibria->add_option("--alpha-deg", eq.alpha_deg, "in-plane thrust angle, degrees (default 70)")->check(CLI::Range(-720.0, 720.0));
  equilibria->add_option("--beta-deg", eq.beta_deg, "out-of-plane angle, degrees (default 0)")->check(CLI::Range(-90.0, 90.0));
  equilibria->add_option("--json", eq.json, "also write the equilibria as JSON");

  std::string map_file;
  double periodic_tol = 1e-10, mission_days = 1826.25;
  CLI::App* periodic = app.add_subcommand("periodic", "cr3bp: refine periodic orbits from a Poincare-map results file into its /periodic_orbits table");
  periodic->add_option("map", map_file, "results file of a cr3bp map campaign")->required()->check(CLI::ExistingFile);
  periodic->add_option("--tolerance", periodic_tol, "|x'_k| at the refined x0 (default 1e-10)")->check(CLI::Range(1e-15, 1e-3));
  periodic->add_option("--mission-days", mission_days, "mission time for the mass ratio (default 5 years)")->check(CLI::Range(0.0, 36500.0));

  apps::FrozenOptions fz;
  std::string frozen_out;
  bool no_earth = false;
  CLI::App* frozen = app.add_subcommand("frozen", "frozen-orbit e-I diagram of the averaged zonal + Hill theory at one semi-major axis");
  frozen->add_option("--a-km", fz.a_km, "semi-major axis, km")->required()->check(CLI::Range(1.0, 1e6));
  frozen->add_option("--model", fz.model, "gravity file or model name (default LP150Q-zonals50.cof, through the data path)");
  frozen->add_option("--degree", fz.degree, "zonal truncation N (default: every zonal of the file)")->check(CLI::Range(2, 3000));
  frozen->add_option("--i-deg", fz.i_deg, "inclinations START:STOP:STEP in degrees (default 0.5:89.9:0.1)");
  frozen->add_flag("--no-earth", no_earth, "leave out the Hill (Earth) term");
  frozen->add_option("--sigma", fz.sigma, "also write e-vector diagrams (/evector) at these sigma = eta cos I")->delimiter(',');
  frozen->add_option("--out", frozen_out, "HDF5 file to write (/frozen)")->required();
  frozen->add_option("--data-dir", data_dir, "directory searched first for data files");

  CLI::App* summary = app.add_subcommand("summary", "print a results file as a table");
  summary->add_option("file", summary_file, "results file (HDF5)")->required()->check(CLI::ExistingFile);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  // A file-size limit (ulimit -f) then fails the write with EFBIG, which is reported and
  // resumable like a full disk, instead of killing the process in the middle of a flush.
  std::signal(SIGXFSZ, SIG_IGN);
#ifdef PERILUNE_MPI
  // Under mpirun/srun, `run` is one rank of an MPI campaign: rank 0 writes, the others fly.
  std::unique_ptr<campaigns::MpiSession> mpi;
  if (*run && campaigns::launched_by_mpi()) {
    mpi = std::make_unique<campaigns::MpiSession>(&argc, &argv);
    if (mpi->rank() > 0) {
      try {
        return apps::run_mpi_worker(data_path(data_dir), threads, &g_stop);
      } catch (const std::exception& e) {
        std::cerr << "error (rank " << mpi->rank() << "): " << e.what() << "\n";
        return 1;
      }
    }
  }
  std::unique_ptr<campaigns::MpiDispatcher> dispatcher;  // outlives the guard that reads it
  apps::MpiStartGuard mpi_start(mpi.get());
#endif
  try {
    if (*frozen) {
      fz.earth = !no_earth;
      fz.out = frozen_out;
      return apps::run_frozen(fz, data_path(data_dir), std::cout);
    }
    if (*equilibria) {
      apps::print_equilibria(eq, std::cout);
      return 0;
    }
    if (*periodic) return apps::run_periodic(map_file, periodic_tol, mission_days, std::cout);
    if (*columns) {
      const campaigns::Campaign c = campaign_file.empty()
          ? kinds::parse_campaign("[campaign]\nkind = \"" + (kind_name.empty() ? std::string("lunar") : kind_name) + "\"\n", "--kind")
          : kinds::load_campaign(campaign_file);
      apps::print_columns(c, std::cout);
      return 0;
    }
    if (*summary) {
      apps::print_summary(summary_file, std::cout);
      return 0;
    }
    if (*bench) return apps::run_bench(quick, json_file, data_path(data_dir), std::cout);
    // Long steps before and after the samples (surrogate build, tuning, merge) report on
    // stderr in the samples' style and stop on SIGINT/SIGTERM.
    const campaigns::ProgressMode progress_mode = progress == "bar" ? campaigns::ProgressMode::kBar
                                                  : progress == "log" ? campaigns::ProgressMode::kLog
                                                  : progress == "none" ? campaigns::ProgressMode::kNone
                                                                       : campaigns::ProgressMode::kAuto;
    campaigns::set_setup_channel(&std::cerr, progress_mode, &g_stop);
    if (*merge) {
      const std::size_t pending = campaigns::merge_results(out_file, {shard_files.begin(), shard_files.end()}, overwrite, kinds::registry());
      std::cout << "merged " << shard_files.size() << " file(s) into " << out_file;
      if (pending) std::cout << "; " << pending << " sample(s) still pending (missing shards?)";
      std::cout << "\n";
      return 0;
    }
    campaigns::Campaign c = kinds::load_campaign(campaign_file);
    const io::DataPath data = data_path(data_dir);
    if (*tune) {
      if (c.kind->name() != "lunar" || !lunar::lunar_settings(c).tuning.enabled) throw campaigns::CampaignError(campaign_file + ": key 'control.weights': set weights = \"optimize\" (and optionally [tuning]) to tune");
      if (c.grid_point_count() != 1) throw campaigns::CampaignError(campaign_file + ": perilune tune takes a one-orbit campaign (no [grid]); for grids use weights = \"optimize\" with perilune run");
      const lunar::LunarModels models(c, data);
      const int n = threads > 0 ? threads : campaigns::available_cpus();
      const auto line = campaigns::setup_progress("weight tuning", lunar::lunar_settings(c).tuning.budget, "evaluations");
      const lunar::TuningOutcome o = lunar::tune_sample(c, models, 0, n, &g_stop, line.get());
      if (line) line->finish();
      std::cout << std::setprecision(10) << "best weights: a = " << o.best_weights[0] << ", e = " << o.best_weights[1]
                << ", i = " << o.best_weights[2] << "\nobjective: " << o.default_objective << " (default weights) -> "
                << o.best_objective << " in " << o.history.size() << " evaluations of " << o.horizon_days << " days, "
                << std::setprecision(4)
                << o.core_seconds << " core-seconds\n";
      std::string text = c.text;
      const std::size_t w = text.find("weights = \"optimize\"");
      std::ostringstream repl;
      repl << std::setprecision(17) << "weights = { a = " << o.best_weights[0] << ", e = " << o.best_weights[1]
           << ", i = " << o.best_weights[2] << " }";
      if (w != std::string::npos) text.replace(w, std::string("weights = \"optimize\"").size(), repl.str());
      const std::size_t t = text.find("[tuning]");
      if (t != std::string::npos) {
        const std::size_t next = text.find("\n[", t + 1);
        text.erase(t, next == std::string::npos ? std::string::npos : next + 1 - t);
      }
      const fs::path out = tuned_out.empty() ? fs::path(fs::path(campaign_file).replace_extension("").string() + "-tuned.toml")
                                             : fs::path(tuned_out);
      io::write_text_file(out, text);
      std::cout << "wrote " << out.string() << "\n";
      return 0;
    }
    if (*validate) {
      const auto models = c.kind->build_models(c, data, false);  // checks data files and degrees too
      for (const auto& w : models->warnings) std::cout << "warning: " << w << "\n";
      for (const auto& w : models->notes) std::cout << "note: " << w << "\n";
      std::cout << campaign_file << ": valid\n";
      print_estimate(c, std::cout);
      return 0;
    }
    // run
    fs::path out = out_file.empty() ? fs::path("results") / (c.name + ".h5") : fs::path(out_file);
    if (fs::exists(out) && !overwrite && !resume) {
      std::cerr << "error: " << out.string() << " exists; pass --resume to continue it or --overwrite to replace it\n";
      return 2;
    }
    const fs::path dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (access(dir.c_str(), W_OK) != 0) {
      std::cerr << "error: cannot write to directory " << dir.string() << "\n";
      return 2;
    }
    const auto t0 = std::chrono::steady_clock::now();
    const auto models = c.kind->build_models(c, data, true);
    for (const auto& w : models->warnings) std::cerr << "warning: " << w << "\n";
    for (const auto& w : models->notes) std::cerr << "note: " << w << "\n";
    const std::vector<io::FixedDataset> prepared =
        c.kind->prepare(c, *models, threads > 0 ? threads : campaigns::available_cpus(), std::cerr, &g_stop);
    const double setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    campaigns::RunOptions opt;
    opt.out = out;
    opt.threads = threads;
    opt.overwrite = overwrite;
    opt.resume = resume;
    if (!shard.empty()) {
      std::sscanf(shard.c_str(), "%d/%d", &opt.shard_index, &opt.shard_count);
      opt.shard_index -= 1;
    }
    opt.cancel = &g_stop;
    opt.extra = prepared;
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
#ifdef PERILUNE_MPI
    if (mpi && mpi->size() > 1) {
      dispatcher = std::make_unique<campaigns::MpiDispatcher>(mpi->size());
      opt.executor = dispatcher.get();
      mpi_start.watch(dispatcher.get());
    }
#endif
    opt.progress = progress_mode;
    opt.checkpoint_seconds = checkpoint_seconds;
    const auto s = campaigns::run_campaign(c, *models, opt, std::cerr);
#ifdef PERILUNE_MPI
    if (dispatcher) {
      dispatcher->stop();
      apps::print_dispatcher_stats(*dispatcher, s, mpi->size(), std::cerr);
    }
#endif
    std::cout << "\n";
    apps::print_summary(out, std::cout, 20);
    std::cout << "\nwall time: " << std::fixed << std::setprecision(2) << s.wall_seconds + setup << " s ("
              << setup << " s set-up) on " << s.threads << " thread(s), " << s.writer_seconds << " s of it writing\nresults: " << fs::absolute(out).string() << "\n";
    if (s.interrupted) {
      std::cerr << "interrupted: " << s.n_pending << " sample(s) left pending; continue with --resume\n";
      return 130;
    }
    return s.n_failed > 0 ? 3 : 0;
  } catch (const models::SurrogateBuildCancelled& e) {
    std::cerr << "interrupted: " << e.what() << " (nothing cached; the next run builds it again)\n";
    return 130;
  } catch (const campaigns::RunWriteFailure& e) {
    return write_failure(e, argc, argv);
  } catch (const io::WriteError& e) {
    // An analysis command's output (perilune frozen, periodic, tune, bench --json).
    std::cerr << "error: " << e.what() << "\nFree space (or fix the reason above), then run the command again.\n";
    return kWriteFailed;
  } catch (const campaigns::RunRefused& e) {
    return input_error(e);
  } catch (const campaigns::CampaignError& e) {
    return input_error(e);
  } catch (const io::DataNotFound& e) {
    return input_error(e);
  } catch (const io::GravityFileError& e) {
    return input_error(e);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
