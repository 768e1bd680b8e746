#include "campaigns/key_reference.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

#include "campaigns/precision_stop_settings.hpp"
#include "campaigns/subset_simulation.hpp"

namespace perilune::campaigns {

std::vector<KeyDoc> numeric_key_docs(const std::vector<NumericKey>& keys, const std::map<std::string, std::string>& meanings) {
  std::vector<KeyDoc> out;
  std::set<std::string> used;
  // Every kind has the horizon key (campaigns/campaign.hpp): its meaning is the engine's unless
  // the kind gives its own.
  static const std::string horizon = "the flight's horizon: a sample that lives this long ends as max_duration";
  for (const NumericKey& k : keys) {
    auto it = meanings.find(k.name);
    if (it == meanings.end() && k.name != kHorizonKey) throw std::logic_error("key reference: numeric key " + k.name + " has no meaning line");
    used.insert(k.name);
    KeyDoc d;
    d.key = k.name;
    d.type = "number";
    d.unit = k.unit == "1" ? "" : k.unit;
    d.default_text = k.optional() ? "" : number_text(k.default_value);
    d.valid = k.range.describe();
    d.varies = true;
    d.meaning = it != meanings.end() ? it->second : horizon;
    out.push_back(d);
  }
  for (const auto& [name, meaning] : meanings)
    if (!used.count(name)) throw std::logic_error("key reference: a meaning names " + name + ", which is not in the key table");
  return out;
}

std::vector<KeyDoc> generic_key_docs() {
  const Campaign defaults;
  const SubsetSettings subset;
  const PrecisionStop stop;
  const SensitivitySettings sens;
  const GridRefinement refine;
  return {
      {"campaign.name", "string", "", "the file's stem", "any text", false, "the campaign's name, stored in the results file"},
      {"campaign.kind", "string", "", "lunar", "a kind this reference lists", false,
       "the mission kind: which sections, keys, models and result columns the campaign has"},
      {"campaign.seed", "integer", "", std::to_string(defaults.seed), ">= 0", false,
       "the master seed: the same seed gives the same samples on any thread count, shard or rank"},
      {"output.trajectory_step_min", "number", "min", number_text(defaults.trajectory_step_min), ">= 0", false,
       "the spacing of the stored trajectories (0: none)"},
      {"output.trajectory", "array of strings", "", "the kind's default variables", "the kind's trajectory variables (perilune columns)",
       false, "which variables each stored trajectory holds"},
      {"grid.<key>", "array or table", "", "", "a list of values, or { start, stop, step }", false,
       "one full-factorial axis over the numeric key <key> (e.g. \"orbit.i_deg\")"},
      {"grid.refine", "table", "", "", "{ value, levels, threshold, axes }", false,
       "adaptive refinement of a map: midpoints where neighbouring cells of a result column differ"},
      {"grid.refine.value", "string", "", "", "a one-value result column", false, "the column whose neighbours are compared"},
      {"grid.refine.levels", "integer", "", "", "[1, 8]", false, "how many times a cell may be halved"},
      {"grid.refine.threshold", "number", "", number_text(refine.threshold), "> 0", false,
       "the relative difference between neighbours that calls for a midpoint"},
      {"grid.refine.axes", "array of strings", "", "every axis with two values or more", "grid keys", false, "the axes refined"},
      {"dispersion.samples_per_point", "integer", "", "1", "[1, 1e7]", false, "the samples flown around every grid point"},
      {"dispersion.sampler", "string", "", "random", "random, lhs, sobol", false,
       "how the uniform draws behind the distributions are placed (independent, Latin hypercube, scrambled Sobol')"},
      {"dispersion.<key>", "table", "", "", "{ normal = S }, { normal_pct = P }, { uniform = [LO, HI] }, "
                                              "{ truncated_normal = { sigma, min, max } }, { lognormal = { median, sigma_ln } }, "
                                              "{ rayleigh = S }, { discrete = { values, weights } }",
       false, "the distribution of the numeric key <key> around its nominal value"},
      {"dispersion.stop", "table", "", "", "{ event, half_width } or { metric, statistic, relative_half_width }, optional block", false,
       "fly each grid point block by block until its 95 % interval is this narrow; the rest are stored as skipped"},
      {"dispersion.stop.event", "string", "", "", "a name of [events] or of the kind's proportions", false,
       "the proportion whose Clopper-Pearson half-width is the target"},
      {"dispersion.stop.half_width", "number", "", "", "(0, 0.5)", false, "the target half-width of the event's 95 % interval"},
      {"dispersion.stop.metric", "string", "", "", "a one-value result column", false, "the column whose statistic is the target"},
      {"dispersion.stop.statistic", "string", "", "", "mean, q05, q50, q95", false, "the statistic of the metric"},
      {"dispersion.stop.relative_half_width", "number", "", "", "(0, 1)", false,
       "the target half-width of the statistic's 95 % interval, relative to the statistic"},
      {"dispersion.stop.block", "integer", "", std::to_string(stop.block), "[1, 1e6]", false, "samples flown between two looks at the interval"},
      {"statistics.sensitivity", "string", "", sens.method, "none, sobol", false,
       "Sobol' first-order and total indices of the result columns over the dispersed inputs (Saltelli design)"},
      {"statistics.sensitivity_columns", "array of strings", "", "the kind's metrics", "one-value result columns", false,
       "the columns the indices are computed for"},
      {"statistics.bootstrap_resamples", "integer", "", std::to_string(sens.bootstrap), "[0, 100000]", false,
       "bootstrap resamples behind the indices' 95 % intervals"},
      {"events.<name>", "string", "", "", "an expression over result columns: comparisons, and, or, not, status == 'impact'", false,
       "a named event: /statistics/<name> holds its proportion with Wilson and Clopper-Pearson intervals"},
      {"rare_event.metric", "string", "", "", "a one-value /results column", false, "the column whose tail probability is estimated"},
      {"rare_event.below", "number", "", "", "finite; give below or above", false, "failure is metric < below"},
      {"rare_event.above", "number", "", "", "finite; give below or above", false, "failure is metric > above"},
      {"rare_event.method", "string", "", "subset", "subset", false, "the estimator: subset simulation (Au & Beck 2001)"},
      {"rare_event.samples_per_level", "integer", "", std::to_string(subset.samples_per_level), "[10, 1e7]", false,
       "samples per level N (level 0 is the dispersion's samples)"},
      {"rare_event.level_probability", "number", "", number_text(subset.level_probability), "(0, 0.5], N p0 and 1 / p0 whole", false,
       "the conditional probability p0 of each level"},
      {"rare_event.max_levels", "integer", "", std::to_string(subset.max_levels), "[1, 50]", false, "levels after level 0 at most"},
      {"rare_event.proposal", "string", "", "conditional", "conditional, random_walk", false,
       "the Markov-chain proposal in standard-normal space (conditional sampling or a component-wise random walk)"},
  };
}

std::vector<std::string> sections_of(const std::vector<KeyDoc>& docs) {
  std::vector<std::string> out;
  for (const KeyDoc& d : docs) {
    const std::string sec = d.key.substr(0, d.key.rfind('.'));
    if (std::find(out.begin(), out.end(), sec) == out.end()) out.push_back(sec);
  }
  return out;
}

namespace {

// A Markdown table cell: pipes and angle brackets escaped (a <placeholder> is not HTML), never empty.
std::string cell(const std::string& s) {
  if (s.empty()) return "-";
  std::string o;
  for (char ch : s) o += ch == '|' ? std::string("\\|") : ch == '<' ? std::string("&lt;") : ch == '>' ? std::string("&gt;") : std::string(1, ch);
  return o;
}

void print_docs(const std::vector<KeyDoc>& docs, bool markdown, std::ostream& out) {
  for (const std::string& sec : sections_of(docs)) {
    if (markdown) {
      out << "\n### [" << sec << "]\n\n| key | type | unit | default | valid | grid / dispersion | meaning |\n|---|---|---|---|---|---|---|\n";
    } else {
      out << "\n[" << sec << "]\n";
    }
    for (const KeyDoc& d : docs) {
      if (d.key.substr(0, d.key.rfind('.')) != sec) continue;
      const std::string leaf = d.key.substr(d.key.rfind('.') + 1);
      if (markdown) {
        out << "| `" << leaf << "` | " << cell(d.type) << " | " << cell(d.unit) << " | " << cell(d.default_text) << " | "
            << cell(d.valid) << " | " << (d.varies ? "yes" : "no") << " | " << cell(d.meaning) << " |\n";
      } else {
        out << "  " << d.key << "  (" << d.type << (d.unit.empty() ? "" : ", " + d.unit)
            << (d.default_text.empty() ? "" : ", default " + d.default_text) << (d.varies ? ", grid/dispersion" : "") << ")\n"
            << "      valid: " << d.valid << "\n      " << d.meaning << "\n";
      }
    }
  }
}

}  // namespace

void print_key_reference(const std::vector<std::pair<std::string, std::vector<KeyDoc>>>& kinds, bool markdown, std::ostream& out) {
  if (markdown) {
    out << "# Campaign keys\n\n"
           "Every key a campaign file accepts: the engine's sections, which every kind has, then each\n"
           "kind's own. A numeric key (\"grid / dispersion: yes\") may be an axis of `[grid]` or a key of\n"
           "`[dispersion]`, named by its dotted name (`\"orbit.i_deg\"`). Unknown keys are errors. This page\n"
           "is the output of `perilune keys --markdown`; `perilune keys --kind K` prints one kind.\n";
  }
  out << (markdown ? "\n## Every kind\n" : "Every kind:\n");
  print_docs(generic_key_docs(), markdown, out);
  for (const auto& [name, docs] : kinds) {
    out << (markdown ? "\n## Kind `" + name + "`\n" : "\nKind " + name + ":\n");
    print_docs(docs, markdown, out);
  }
}

}  // namespace perilune::campaigns
