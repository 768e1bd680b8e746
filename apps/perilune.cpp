// perilune: the command line (../shared/spec/interface.md). Exit status: 0 all samples ended
// normally; 2 usage, campaign-file or data error (nothing written); 3 at least one sample
// failed (the rest are kept); 1 anything else.
#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <iomanip>
#include <fstream>
#include <iostream>
#include <sstream>
#include <unistd.h>

#include "apps/bench_command.hpp"
#include "apps/summary_printer.hpp"
#include "campaigns/campaign.hpp"
#include "campaigns/campaign_models.hpp"
#include "campaigns/campaign_runner.hpp"
#include "campaigns/tuning.hpp"
#include "io/data_path.hpp"
#include "io/gravity_readers.hpp"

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

io::DataPath data_path(const std::string& dir) {
  return dir.empty() ? io::DataPath() : io::DataPath(fs::path(dir));
}

void print_estimate(const campaigns::Campaign& c, std::ostream& out) {
  // Force evaluations per simulated day at 50 km: ~15,000 at tolerance 1e-10 (measured on the
  // maintained 20 mN preset: 1.75e6 evaluations in 114 days), scaled with the tolerance like an
  // 8th-order method. Cost per evaluation: ~0.7 ns per coefficient pair (degree 165: 9.9 us,
  // bench/gravity_bench) plus ~3 us for the rest of the force model and the control law; the
  // surrogate costs ~0.45 us at any degree (bench/surrogate_bench). Method "stormer" spends one
  // evaluation per step on coast arcs: at most 86400 / step_s per day, and never more than
  // the RKF7(8) figure (thrust arcs are flown adaptively).
  double core_seconds = 0.0;
  for (std::size_t k = 0; k < c.sample_count(); ++k) {
    const campaigns::Scenario s = c.sample(k);
    double evals_per_day = 15000.0 * std::pow(1e-10 / s.tolerance, 0.125);
    if (c.method == "stormer") evals_per_day = std::min(evals_per_day, 86400.0 / s.step_s);
    const double evals = s.max_days * evals_per_day;
    const double field = c.surrogate == "grid" ? std::min(0.45e-6, 0.7e-9 * (s.degree + 2.0) * (s.degree + 3.0) / 2.0)
                                               : 0.7e-9 * (s.degree + 2.0) * (s.degree + 3.0) / 2.0;
    const double per_eval = field + 3.0e-6;
    core_seconds += evals * per_eval;
  }
  const int cpus = campaigns::available_cpus();
  out << "samples: " << c.sample_count() << "\n"
      << "estimated cost (upper bound, every sample flown to max_days): " << std::fixed << std::setprecision(0)
      << core_seconds << " core-seconds, about " << std::setprecision(1) << core_seconds / cpus / 60.0
      << " minutes on " << cpus << " CPU(s)\n";
}

}  // namespace

int main(int argc, char** argv) {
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
  run->add_option("--threads", threads, "worker threads (default: every CPU this process may use)")->check(CLI::NonNegativeNumber);
  auto* ow = run->add_flag("--overwrite", overwrite, "replace an existing results file");
  run->add_flag("--resume", resume, "continue an interrupted run of the same campaign (hash must match)")->excludes(ow);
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
  tune->add_option("--threads", threads, "worker threads (default: every CPU this process may use)")->check(CLI::NonNegativeNumber);
  tune->add_option("--data-dir", data_dir, "directory searched first for data files");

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
  try {
    if (*summary) {
      apps::print_summary(summary_file, std::cout);
      return 0;
    }
    if (*bench) return apps::run_bench(quick, json_file, data_path(data_dir), std::cout);
    if (*merge) {
      const std::size_t pending = campaigns::merge_results(out_file, {shard_files.begin(), shard_files.end()}, overwrite);
      std::cout << "merged " << shard_files.size() << " file(s) into " << out_file;
      if (pending) std::cout << "; " << pending << " sample(s) still pending (missing shards?)";
      std::cout << "\n";
      return 0;
    }
    campaigns::Campaign c = campaigns::load_campaign(campaign_file);
    const io::DataPath data = data_path(data_dir);
    if (*tune) {
      if (!c.tuning.enabled) throw campaigns::CampaignError(campaign_file + ": key 'control.weights': set weights = \"optimize\" (and optionally [tuning]) to tune");
      if (c.grid_point_count() != 1) throw campaigns::CampaignError(campaign_file + ": perilune tune takes a one-orbit campaign (no [grid]); for grids use weights = \"optimize\" with perilune run");
      const campaigns::CampaignModels models(c, data);
      const int n = threads > 0 ? threads : campaigns::available_cpus();
      const campaigns::TuningOutcome o = campaigns::tune_sample(c, models, 0, n);
      std::cout << std::setprecision(10) << "best weights: a = " << o.best_weights[0] << ", e = " << o.best_weights[1]
                << ", i = " << o.best_weights[2] << "\nobjective: " << o.default_objective << " (default weights) -> "
                << o.best_objective << " in " << o.history.size() << " evaluations, " << std::setprecision(4)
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
      std::ofstream(out) << text;
      std::cout << "wrote " << out.string() << "\n";
      return 0;
    }
    if (*validate) {
      const campaigns::CampaignModels models(c, data, false);  // checks data files and degrees too
      for (const auto& w : models.warnings) std::cout << "warning: " << w << "\n";
      for (const auto& w : models.notes) std::cout << "note: " << w << "\n";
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
    const campaigns::CampaignModels models(c, data);
    for (const auto& w : models.warnings) std::cerr << "warning: " << w << "\n";
    for (const auto& w : models.notes) std::cerr << "note: " << w << "\n";
    std::vector<io::FixedDataset> tuning_tables;
    if (c.tuning.enabled) {
      const int n = threads > 0 ? threads : campaigns::available_cpus();
      tuning_tables = campaigns::tuning_datasets(campaigns::tune_campaign(c, models, n, std::cerr, &g_stop));
    }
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
    opt.extra = tuning_tables;
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    opt.progress = progress == "bar" ? campaigns::ProgressMode::kBar
                   : progress == "log" ? campaigns::ProgressMode::kLog
                   : progress == "none" ? campaigns::ProgressMode::kNone
                                        : campaigns::ProgressMode::kAuto;
    const auto s = campaigns::run_campaign(c, models, opt, std::cerr);
    std::cout << "\n";
    apps::print_summary(out, std::cout, 20);
    std::cout << "\nwall time: " << std::fixed << std::setprecision(2) << s.wall_seconds + setup << " s ("
              << setup << " s set-up) on " << s.threads << " thread(s)\nresults: " << fs::absolute(out).string() << "\n";
    if (s.interrupted) {
      std::cerr << "interrupted: " << s.n_pending << " sample(s) left pending; continue with --resume\n";
      return 130;
    }
    return s.n_failed > 0 ? 3 : 0;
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
