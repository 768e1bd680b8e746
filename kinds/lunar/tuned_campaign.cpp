#include "kinds/lunar/tuned_campaign.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <vector>

#include "campaigns/campaign_runner.hpp"
#include "campaigns/progress.hpp"
#include "io/write_error.hpp"
#include "kinds/lunar/lunar_inputs.hpp"
#include "kinds/lunar/lunar_kind.hpp"
#include "kinds/lunar/lunar_models.hpp"
#include "kinds/lunar/tuning.hpp"
#include "kinds/registry.hpp"

namespace perilune::lunar {

namespace {

// Byte offset of a toml++ source position (1-based line and column) in `text`.
std::size_t offset_of(const std::string& text, const toml::source_position& p) {
  std::size_t at = 0;
  for (toml::source_index line = 1; line < p.line; ++line) at = text.find('\n', at) + 1;
  return at + (p.column - 1);
}

// Byte range of the lines from `first_line` up to (not including) `end_line` (0: to the end).
std::pair<std::size_t, std::size_t> line_range(const std::string& text, toml::source_index first_line, toml::source_index end_line) {
  const std::size_t b = offset_of(text, {first_line, 1});
  const std::size_t e = end_line == 0 ? text.size() : offset_of(text, {end_line, 1});
  return {b, e};
}

}  // namespace

std::string campaign_with_weights(const std::string& text, const std::string& name, const std::array<double, 3>& w) {
  const toml::table root = toml::parse(text, name);
  const toml::node* weights = root.at_path("control.weights").node();
  if (!weights) throw campaigns::CampaignError(name + ": no [control] weights to replace");
  std::ostringstream table;
  table << std::setprecision(17) << "{ a = " << w[0] << ", e = " << w[1] << ", i = " << w[2] << " }";
  struct Edit {
    std::size_t begin, end;
    std::string with;
  };
  std::vector<Edit> edits{{offset_of(text, weights->source().begin), offset_of(text, weights->source().end), table.str()}};
  if (const toml::node* tuning = root.get("tuning")) {
    // The section runs to the next top-level table's header (or the end of the file).
    const toml::source_index first = tuning->source().begin.line;
    toml::source_index next = 0;
    for (const auto& [key, node] : root)
      if (node.source().begin.line > first && (next == 0 || node.source().begin.line < next)) next = node.source().begin.line;
    const auto [b, e] = line_range(text, first, next);
    edits.push_back({b, e, ""});
  }
  std::sort(edits.begin(), edits.end(), [](const Edit& a, const Edit& b) { return a.begin > b.begin; });  // last first
  std::string out = text;
  for (const Edit& e : edits) out.replace(e.begin, e.end - e.begin, e.with);
  return out;
}

int tune_campaign_file(const TuneRequest& r, std::ostream& out) {
  const LunarCampaign c = load_lunar_campaign(r.campaign);  // another kind: refused at [campaign] kind
  const std::string file = r.campaign.string();
  if (!c.settings().tuning.enabled)
    throw campaigns::CampaignError(file + ": key 'control.weights': set weights = \"optimize\" (and optionally [tuning]) to tune");
  if (c.grid_point_count() != 1)
    throw campaigns::CampaignError(file + ": perilune tune takes a one-orbit campaign (no [grid]); for grids use weights = \"optimize\" with perilune run");
  const LunarModels models(c, r.data);
  const int n = r.threads > 0 ? r.threads : campaigns::available_cpus();
  const auto line = campaigns::setup_progress("weight tuning", c.settings().tuning.budget, "evaluations");
  const TuningOutcome o = tune_sample(c, models, 0, n, r.cancel, line.get());
  if (line) line->finish();
  out << std::setprecision(10) << "best weights: a = " << o.best_weights[0] << ", e = " << o.best_weights[1]
      << ", i = " << o.best_weights[2] << "\nobjective: " << o.default_objective << " (default weights) -> " << o.best_objective
      << " in " << o.history.size() << " evaluations of " << o.horizon_days << " days, " << std::setprecision(4) << o.core_seconds
      << " core-seconds\n";
  const std::filesystem::path to =
      r.out.empty() ? std::filesystem::path(std::filesystem::path(r.campaign).replace_extension("").string() + "-tuned.toml") : r.out;
  io::write_text_file(to, campaign_with_weights(c.text, file, o.best_weights));
  out << "wrote " << to.string() << "\n";
  return 0;
}

}  // namespace perilune::lunar
