#pragma once
// Tuning the liu2022 weights per orbit ([control] weights = "optimize", `perilune tune`).
//
// Search space: x = log10(W_k / W_k,auto) for k = a, e, i, in [-log10_range, +log10_range]^3,
// so x = 0 is the default 1/delta_start^2 and always part of the first population: the result
// is never worse than the start on its own objective.
// Objective (minimized), from one propagation of the horizon (`horizon_days`, by default per
// orbit from its nodal cycle: kinds/lunar/tuning_horizon.hpp) with candidate weights:
//   J = fuel used per day [kg/day] x (1 + 100 f_out)   if the orbit survives the horizon,
//   J = 1000 + (horizon - lifetime) [days]             if it impacts within the horizon,
// with f_out the time fraction of maintenance spent with some |Delta_k| above its start
// tolerance (the band the law is meant to keep). Lower fuel per day at the same band means
// more maintained days from the same fuel.
// Optimizers (ESA pagmo): "pso" - generational particle swarm (pso_gen), each generation's
// candidates evaluated in parallel on Perilune's TBB workers; "cmaes" - CMA-ES, candidates one
// after another. Both seeded from the campaign seed: same campaign, same weights.
#include <array>
#include <atomic>
#include <iosfwd>
#include <vector>

#include "campaigns/campaign.hpp"
#include "campaigns/progress.hpp"
#include "io/results_file.hpp"
#include "kinds/lunar/lunar_flight.hpp"
#include "kinds/lunar/lunar_models.hpp"

namespace perilune::lunar {

using campaigns::Campaign;

struct TuningOutcome {
  std::size_t sample = 0;  // the sample whose inputs were tuned
  std::array<double, 3> auto_weights{}, best_weights{};
  double default_objective = 0.0, best_objective = 0.0;
  double horizon_days = 0.0;  // of every candidate propagation (tuning_horizon.hpp)
  std::vector<std::array<double, 4>> history;  // per evaluation: x_a, x_e, x_i, J
  double core_seconds = 0.0;
};

double tuning_objective(const LunarOutcome& r, double horizon_days);

// progress (optional) counts this orbit's evaluations after progress_offset earlier ones.
TuningOutcome tune_sample(const Campaign& c, const LunarModels& m, std::size_t sample, int threads,
                          const std::atomic<bool>* cancel = nullptr, campaigns::ProgressLine* progress = nullptr,
                          double progress_offset = 0.0);

// Tunes every grid point (per = "orbit") or every sample (per = "sample") and stores the
// weights as per-sample overrides of the control.weights.* keys (c.overrides).
std::vector<TuningOutcome> tune_campaign(Campaign& c, const LunarModels& m, int threads, std::ostream& log,
                                         const std::atomic<bool>* cancel = nullptr);

// The outcomes as /tuning datasets of the results file.
std::vector<io::FixedDataset> tuning_datasets(const std::vector<TuningOutcome>& outcomes);

}  // namespace perilune::lunar
