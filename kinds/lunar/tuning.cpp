#include "kinds/lunar/tuning.hpp"

#include <sstream>

#include "campaigns/progress.hpp"
#include "kinds/lunar/tuning_horizon.hpp"

#include <pagmo/algorithms/cmaes.hpp>
#include <pagmo/algorithms/pso_gen.hpp>
#include <pagmo/batch_evaluators/member_bfe.hpp>
#include <pagmo/bfe.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <ostream>

#include "engine/random_streams.hpp"
#include "models/constants.hpp"
#include "engine/parallel_region.hpp"

namespace perilune::lunar {

double tuning_objective(const LunarOutcome& r, double horizon_days) {
  if (r.status == io::SampleStatus::kFailed || r.status == io::SampleStatus::kPending) return 1e6;
  if (r.status == io::SampleStatus::kImpact && r.lifetime_days < horizon_days)
    return 1000.0 + (horizon_days - r.lifetime_days);
  const double f_out = std::isnan(r.out_of_band_fraction) ? 0.0 : r.out_of_band_fraction;
  return r.fuel_used_kg / horizon_days * (1.0 + 100.0 * f_out);
}

namespace {

struct Shared {
  const Campaign* c;
  const LunarModels* m;
  LunarInputs base;
  std::size_t index;
  double horizon_days;  // this orbit's (tuning_horizon.hpp)
  std::array<double, 3> auto_w;
  int threads;
  const std::atomic<bool>* cancel;
  std::mutex mu;
  std::vector<std::array<double, 4>> history;
  double core_seconds = 0.0;
  campaigns::ProgressLine* progress = nullptr;  // evaluations so far (offset + history), best J
  double progress_offset = 0.0;
  // Called with mu held after history grew.
  void report() const {
    if (!progress) return;
    double best = history.front()[3];
    for (const auto& h : history) best = std::min(best, h[3]);
    std::ostringstream extra;
    extra << "best objective " << best;
    progress->update(progress_offset + static_cast<double>(history.size()), extra.str());
  }
};

double evaluate(Shared& sh, const double* x, double& seconds) {
  LunarInputs s = sh.base;
  s.max_days = sh.horizon_days;
  s.weight_a = sh.auto_w[0] * std::pow(10.0, x[0]);
  s.weight_e = sh.auto_w[1] * std::pow(10.0, x[1]);
  s.weight_i = sh.auto_w[2] * std::pow(10.0, x[2]);
  const LunarOutcome r = fly_scenario(*sh.c, *sh.m, s, sh.index, sh.cancel, false);
  seconds = r.wall_seconds;
  return tuning_objective(r, sh.horizon_days);
}

// The pagmo problem: 3 log-weights, one objective; batch_fitness runs a generation on TBB.
struct WeightProblem {
  std::shared_ptr<Shared> sh;
  double range = 2.0;

  pagmo::vector_double fitness(const pagmo::vector_double& x) const {
    double sec = 0.0;
    const double J = evaluate(*sh, x.data(), sec);
    std::lock_guard<std::mutex> lock(sh->mu);
    sh->history.push_back({x[0], x[1], x[2], J});
    sh->core_seconds += sec;
    sh->report();
    return {J};
  }
  pagmo::vector_double batch_fitness(const pagmo::vector_double& dvs) const {
    const std::size_t n = dvs.size() / 3;
    std::vector<double> J(n), sec(n);
    tbb::task_arena arena(std::max(1, sh->threads));
    const engine::ParallelRegion region;
    arena.execute([&] {
      // One candidate per task: their costs differ by orders of magnitude (an early impact
      // versus a full horizon), so chunks of several would leave a thread idle.
      // (The index form: the range object TBB splits between workers stays in its own frames.)
      tbb::parallel_for(
          std::size_t{0}, n,
          region.body([&](std::size_t k) { J[k] = evaluate(*sh, &dvs[3 * k], sec[k]); }),
          tbb::simple_partitioner());
    });
    region.joined();
    std::lock_guard<std::mutex> lock(sh->mu);
    for (std::size_t k = 0; k < n; ++k) {  // recorded in candidate order: reproducible
      sh->history.push_back({dvs[3 * k], dvs[3 * k + 1], dvs[3 * k + 2], J[k]});
      sh->core_seconds += sec[k];
    }
    sh->report();
    return J;
  }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {{-range, -range, -range}, {range, range, range}};
  }
  std::string get_name() const { return "perilune liu2022 weights"; }
};

}  // namespace

TuningOutcome tune_sample(const Campaign& c, const LunarModels& m, std::size_t sample, int threads,
                          const std::atomic<bool>* cancel, campaigns::ProgressLine* progress, double progress_offset) {
  auto sh = std::make_shared<Shared>();
  sh->progress = progress;
  sh->progress_offset = progress_offset;
  sh->c = &c;
  sh->m = &m;
  sh->base = lunar_inputs(c.sample(sample));
  const TuningSpec& tuning = m.settings().tuning;
  sh->index = sample;
  sh->horizon_days = tuning_horizon_days(m, sh->base);
  const double deg = models::constants::kDeg;
  sh->auto_w = {1.0 / (sh->base.start_a_km * sh->base.start_a_km), 1.0 / (sh->base.start_e * sh->base.start_e),
                1.0 / std::pow(sh->base.start_i_deg * deg, 2)};
  sh->threads = threads;
  sh->cancel = cancel;
  const double R = tuning.log10_range;
  const int budget = tuning.budget;
  const engine::RandomStream rs(c.seed, engine::stream_id("tuning"));
  const unsigned algo_seed = static_cast<unsigned>(rs.bits(sample, 0, 7)[0] & 0xffffffffu);

  WeightProblem wp{sh, R};
  pagmo::problem prob{wp};
  const int P = std::clamp(budget / 6, 4, 16);
  // Initial population: the default weights (x = 0) plus random points, evaluated together.
  pagmo::vector_double dvs(3 * P);
  for (int k = 1; k < P; ++k)
    for (int d = 0; d < 3; ++d) dvs[3 * k + d] = -R + 2 * R * rs.uniform(sample, static_cast<std::uint64_t>(k), static_cast<std::uint64_t>(d));
  const pagmo::vector_double J0 = wp.batch_fitness(dvs);
  pagmo::population pop{prob, 0u, algo_seed};
  for (int k = 0; k < P; ++k) pop.push_back(pagmo::vector_double(dvs.begin() + 3 * k, dvs.begin() + 3 * k + 3), {J0[k]});
  const unsigned generations = static_cast<unsigned>(std::max(0, (budget - P) / P));
  if (generations > 0) {
    if (tuning.optimizer == "cmaes") {
      pagmo::cmaes algo(generations, -1, -1, -1, -1, 0.5 * R, 1e-6, 1e-6, false, true, algo_seed);
      pop = algo.evolve(pop);
    } else {
      pagmo::pso_gen algo(generations, 0.7298, 2.05, 2.05, 0.5, 5u, 2u, 4u, false, algo_seed);
      algo.set_bfe(pagmo::bfe{pagmo::member_bfe{}});
      pop = algo.evolve(pop);
    }
  }
  TuningOutcome out;
  out.sample = sample;
  out.auto_weights = sh->auto_w;
  out.horizon_days = sh->horizon_days;
  out.history = sh->history;
  out.core_seconds = sh->core_seconds;
  out.default_objective = J0[0];
  // Best over every evaluation made (the start included), first one on ties.
  std::size_t best = 0;
  for (std::size_t k = 1; k < out.history.size(); ++k)
    if (out.history[k][3] < out.history[best][3]) best = k;
  out.best_objective = out.history[best][3];
  for (int d = 0; d < 3; ++d) out.best_weights[d] = sh->auto_w[d] * std::pow(10.0, out.history[best][d]);
  return out;
}

std::vector<TuningOutcome> tune_campaign(Campaign& c, const LunarModels& m, int threads, std::ostream& log,
                                         const std::atomic<bool>* cancel) {
  const std::size_t N = c.dispersion.samples_per_point;
  const bool per_sample = m.settings().tuning.per == "sample";
  const std::size_t targets = per_sample ? c.sample_count() : c.grid_point_count();
  if (c.refine.enabled())
    throw campaigns::CampaignError(c.path.string() + ": key 'grid.refine': cannot be combined with [control] weights = \"optimize\" "
                                   "(refinement candidates are not tuned orbits); tune the orbits first (perilune tune) and refine with the weights given");
  std::vector<TuningOutcome> outcomes;
  std::vector<std::array<double, 3>> weights(c.sample_count());
  // Evaluations done of the whole budget, best objective of the orbit being tuned, ETA.
  const std::unique_ptr<campaigns::ProgressLine> line = campaigns::setup_progress(
      "weight tuning", static_cast<double>(targets) * m.settings().tuning.budget, "evaluations");
  double evaluations = 0.0;
  for (std::size_t t = 0; t < targets; ++t) {
    const std::size_t sample = per_sample ? t : t * N;
    TuningOutcome o = tune_sample(c, m, sample, threads, cancel, line.get(), evaluations);
    evaluations += static_cast<double>(o.history.size());
    log << "tuned " << (per_sample ? "sample " : "grid point ") << t << ": J " << o.default_objective << " -> "
        << o.best_objective << " with W = (" << o.best_weights[0] << ", " << o.best_weights[1] << ", "
        << o.best_weights[2] << ") in " << o.history.size() << " evaluations of " << o.horizon_days << " days, " << o.core_seconds
        << " core-s\n"
        << std::flush;
    if (per_sample) {
      weights[t] = o.best_weights;
    } else {
      for (std::size_t j = 0; j < N; ++j) weights[t * N + j] = o.best_weights;
    }
    outcomes.push_back(std::move(o));
    if (cancel && cancel->load()) break;
  }
  const std::size_t ka = lunar_key_index("control.weights.a"), ke = lunar_key_index("control.weights.e"),
                    ki = lunar_key_index("control.weights.i");
  if (c.overrides.empty()) c.overrides.assign(c.sample_count(), {});
  for (std::size_t k = 0; k < c.sample_count(); ++k)
    for (const auto& kv : {std::pair{ka, weights[k][0]}, std::pair{ke, weights[k][1]}, std::pair{ki, weights[k][2]}})
      c.overrides[k].push_back(kv);
  return outcomes;
}

std::vector<io::FixedDataset> tuning_datasets(const std::vector<TuningOutcome>& outs) {
  const std::size_t n = outs.size();
  std::size_t longest = 0;
  for (const auto& o : outs) longest = std::max(longest, o.history.size());
  io::FixedDataset sample{"tuning", "sample", "1", "sample whose inputs were tuned (its grid point's samples share the weights)", {n}, {}, {"tuned_sample"}};
  io::FixedDataset autow{"tuning", "auto_weights", "km^-2, 1, rad^-2", "1/delta_start^2 (the starting point)", {n, 3}, {}, {"tuned_sample", "weight"}};
  io::FixedDataset best{"tuning", "best_weights", "km^-2, 1, rad^-2", "tuned W_a, W_e, W_i", {n, 3}, {}, {"tuned_sample", "weight"}};
  io::FixedDataset j0{"tuning", "default_objective", "kg/day or penalty", "objective J at the default weights", {n}, {}, {"tuned_sample"}};
  io::FixedDataset j1{"tuning", "best_objective", "kg/day or penalty", "objective J at the tuned weights", {n}, {}, {"tuned_sample"}};
  io::FixedDataset cost{"tuning", "core_seconds", "s", "CPU time of the candidate propagations", {n}, {}, {"tuned_sample"}};
  io::FixedDataset horizon{"tuning", "horizon_days", "day", "objective horizon of the candidate propagations", {n}, {}, {"tuned_sample"}};
  io::FixedDataset hist{"tuning", "history", "1", "per evaluation: log10(W_a/W_a,auto), log10(W_e/...), log10(W_i/...), J", {n, longest, 4}, {}, {"tuned_sample", "evaluation", "history_field"}};
  for (const auto& o : outs) {
    sample.values.push_back(static_cast<double>(o.sample));
    autow.values.insert(autow.values.end(), o.auto_weights.begin(), o.auto_weights.end());
    best.values.insert(best.values.end(), o.best_weights.begin(), o.best_weights.end());
    j0.values.push_back(o.default_objective);
    j1.values.push_back(o.best_objective);
    cost.values.push_back(o.core_seconds);
    horizon.values.push_back(o.horizon_days);
    for (std::size_t k = 0; k < longest; ++k)
      for (int d = 0; d < 4; ++d)
        hist.values.push_back(k < o.history.size() ? o.history[k][static_cast<std::size_t>(d)] : std::nan(""));
  }
  return {sample, autow, best, j0, j1, cost, horizon, hist};
}

}  // namespace perilune::lunar
