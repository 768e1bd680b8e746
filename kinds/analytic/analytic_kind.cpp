#include "kinds/analytic/analytic_kind.hpp"

#include <chrono>
#include <cmath>

#include "campaigns/campaign_parser.hpp"
#include "kinds/registry.hpp"
#include "models/analytic/limit_states.hpp"

namespace perilune::analytic {
namespace {

using campaigns::Campaign;
using campaigns::Scenario;
using campaigns::ValidRange;

// The fixed keys, in /inputs order; function.u1 ... follow.
enum Fixed : std::size_t { kMaxDays, kBeta, kK, kB, kKappa, kE, kReplicate, kFirstInput };

const campaigns::Choices<LimitState> kFunctions = {
    {"linear", LimitState::kLinear}, {"four_branch", LimitState::kFourBranch}, {"parabolic", LimitState::kParabolic}};

class AnalyticModels final : public campaigns::KindModels {};

// "u3": appended, not concatenated (GCC 12 reports a false -Wrestrict on "u" + to_string, PR 105329).
std::string input_leaf(std::size_t i) {
  std::string leaf = "u";
  leaf.append(std::to_string(i));
  return leaf;
}

}  // namespace

AnalyticKind::AnalyticKind() { make_keys(); }

void AnalyticKind::make_keys() {
  keys_ = {
      {campaigns::kHorizonKey, "day", 1.0, ValidRange::left_open(0, 36500)},
      {"function.beta", "1", 4.0, ValidRange::any()},
      {"function.k", "1", 7.0, ValidRange::any()},
      {"function.b", "1", 5.0, ValidRange::any()},
      {"function.kappa", "1", 0.5, ValidRange::any()},
      {"function.e", "1", 0.1, ValidRange::any()},
      {"function.replicate", "1", 0.0, ValidRange::any()},
  };
  for (std::size_t i = 1; i <= settings_.dimension; ++i) keys_.push_back({"function." + input_leaf(i), "1", 0.0});
}

void AnalyticKind::shape(const toml::table& root, const campaigns::CampaignParser& p) {
  const toml::node* f = root.get("function");
  if (!f || !f->is_table()) return;
  const toml::table& t = *f->as_table();
  if (const toml::node* n = t.get("name")) settings_.function = p.choice(*n, "function.name", kFunctions);
  if (const toml::node* n = t.get("dimension")) {
    settings_.dimension = static_cast<std::size_t>(p.integer(*n, "function.dimension", 1, 1000));
    if (settings_.function != LimitState::kLinear && settings_.dimension != 2)
      p.fail(n->source(), "function.dimension", "the " + campaigns::choice_name(settings_.function, kFunctions) +
                                                    " limit state is two-dimensional: give 2 or leave dimension out");
  }
  make_keys();
}

std::vector<campaigns::KeyDoc> AnalyticKind::key_docs() const {
  std::vector<campaigns::NumericKey> fixed;  // function.u1 ... u<n> depend on dimension: one family line
  for (const campaigns::NumericKey& k : keys_)
    if (k.name.rfind("function.u", 0) != 0) fixed.push_back(k);
  std::vector<campaigns::KeyDoc> docs = campaigns::numeric_key_docs(fixed, {
      {campaigns::kHorizonKey, "unused by the function; kept so every kind has a horizon"},
      {"function.beta", "linear: the reliability index (P(g < 0) = Phi(-beta))"},
      {"function.k", "four_branch: the branches' offset"},
      {"function.b", "parabolic: the offset b"},
      {"function.kappa", "parabolic: the curvature kappa"},
      {"function.e", "parabolic: the shift e"},
      {"function.replicate", "changes nothing but the draws: a grid over it replicates an estimate"},
  });
  docs.insert(docs.begin() + 1, {"function.name", "string", "", campaigns::choice_name(LimitState::kLinear, kFunctions),
                                 campaigns::choice_list(kFunctions), false, "the limit-state function g"});
  docs.insert(docs.begin() + 2, {"function.dimension", "integer", "", "2", "[1, 1000]; 2 for four_branch and parabolic", false,
                                 "linear: the number of inputs n"});
  docs.push_back({"function.u<i>", "number", "", "0", "any finite value", true,
                  "the i-th standard-normal input, i = 1 ... dimension (disperse it: { normal = 1.0 })"});
  return docs;
}

void AnalyticKind::parse(const toml::table& root, campaigns::CampaignParser& p, Scenario& s) {
  const toml::node* f = root.get("function");
  if (!f) return;
  const toml::table& t = p.table(*f, "function");
  std::set<std::string> allowed = {"name", "dimension", "beta", "k", "b", "kappa", "e", "replicate"};
  std::vector<std::string> leaves = {"beta", "k", "b", "kappa", "e", "replicate"};
  for (std::size_t i = 1; i <= settings_.dimension; ++i) {
    allowed.insert(input_leaf(i));
    leaves.push_back(input_leaf(i));
  }
  p.check_keys(t, "function", allowed);
  p.read_numerics(t, "function", leaves, s);
}

void AnalyticKind::check(const Scenario& s, const campaigns::CampaignParser& p) const {
  for (std::size_t k = kBeta; k < keys_.size(); ++k)
    p.require(std::isfinite(s[k]), keys_[k].name, "must be a finite number");
}

double AnalyticKind::g(const Scenario& s) const {
  const double* u = s.values.data() + kFirstInput;
  switch (settings_.function) {
    case LimitState::kLinear: return models::analytic::linear_limit_state(u, settings_.dimension, s[kBeta]);
    case LimitState::kFourBranch: return models::analytic::four_branch_limit_state(u[0], u[1], s[kK]);
    case LimitState::kParabolic: return models::analytic::parabolic_limit_state(u[0], u[1], s[kB], s[kKappa], s[kE]);
  }
  return std::nan("");
}

io::ResultSchema AnalyticKind::schema(const Campaign&) const {
  io::ResultSchema s;
  s.columns.push_back(io::make_column("g", io::ColumnType::kFloat64, "1", "the limit-state function at the sample's inputs (failure: g < 0)",
                                      std::nan(""), true));
  s.stop_events = {{"limit_state_violated", "g < 0 (status impact)"}, {"safe", "g >= 0 (status max_duration)"},
                   {"error", "the sample could not be evaluated (message says why)"},
                   {"invalid_input", "a drawn input is not valid (message says which); never evaluated"}};
  return s;
}

campaigns::StatisticsSpec AnalyticKind::statistics() const {
  campaigns::StatisticsSpec s;
  s.metrics = {"g"};
  s.proportions.push_back({"failure", [](const io::SampleRow& r, const io::ResultSchema& sc) { return r.get(sc, "g") < 0; }});
  return s;
}

double AnalyticKind::core_seconds(const Campaign&, const Scenario&) const {
  // Dominated by the engine's per-sample work (scheduling, writing), not by g: about 2 us.
  return 2e-6;
}

std::unique_ptr<campaigns::KindModels> AnalyticKind::build_models(const Campaign&, const io::DataPath&, bool) const {
  auto m = std::make_unique<AnalyticModels>();
  m->string_attrs = {{"limit_state", campaigns::choice_name(settings_.function, kFunctions)}};
  m->number_attrs = {{"limit_state_dimension", static_cast<double>(settings_.dimension)}};
  return m;
}

io::SampleRow AnalyticKind::fly(const Campaign&, const campaigns::KindModels&, const Scenario& s, std::size_t index,
                                const std::atomic<bool>*, bool) const {
  const auto t0 = std::chrono::steady_clock::now();
  io::SampleRow row;
  row.index = index;
  const double value = g(s);
  row.values = {value};
  if (!std::isfinite(value)) {
    row.status = io::SampleStatus::kFailed, row.stop_event = "error", row.message = "g is not finite at these inputs";
  } else if (value < 0) {
    row.status = io::SampleStatus::kImpact, row.stop_event = "limit_state_violated";
  } else {
    row.status = io::SampleStatus::kMaxDuration, row.stop_event = "safe";
  }
  row.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return row;
}

}  // namespace perilune::analytic

// Registers the kind under [campaign] kind = "analytic" (kinds/registry.hpp).
PERILUNE_REGISTER_KIND(registered_analytic_kind, "analytic", perilune::analytic::AnalyticKind)
