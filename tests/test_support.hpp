#pragma once
// Helpers shared by the tests: the data path as a test sees it, and skipping when a data
// file is absent is NOT offered on purpose: CI has ../shared/data, so a missing file fails.
#include <filesystem>
#include <string>

#include <cmath>
#include <vector>

#include "kinds/registry.hpp"
#include "campaigns/campaign.hpp"
#include "campaigns/campaign_runner.hpp"
#include "kinds/lunar/lunar_flight.hpp"
#include "kinds/lunar/lunar_kind.hpp"
#include "kinds/lunar/lunar_models.hpp"
#include "io/data_path.hpp"
#include "io/gravity_readers.hpp"
#include "io/results_file.hpp"
#include "models/orbital_elements.hpp"

namespace perilune::testing {

inline const models::GravityField& lp165p() {
  static const models::GravityField field = io::load_gravity_model("LP165P", io::DataPath());
  return field;
}

inline std::filesystem::path source_root() { return PERILUNE_SOURCE_ROOT; }

// The CampaignError a campaign text raises when parsed as `name` ("" when it parses).
inline std::string campaign_error_of(const std::string& text, const std::string& name = "bad.toml") {
  try {
    kinds::parse_campaign(text, name);
  } catch (const campaigns::CampaignError& e) {
    return e.what();
  }
  return "";
}

// The 6-day maintained case the integrator tests compare methods on (20 mN, a = 1788 km,
// i = 3 deg, LP165P 30x30, liu2022 law), flown with the given [integrator] lines.
inline lunar::LunarOutcome fly_maintained_6_days(const std::string& integrator_lines) {
  const std::string text =
      "[campaign]\nmax_days = 6.0\n[orbit]\na_km = 1788.0\ne = 0.0005\ni_deg = 3.0\nraan_deg = 240.0\n"
      "[gravity]\ndegree = 30\n[spacecraft]\nthrust_mN = 20.0\n[control]\nlaw = \"liu2022\"\n"
      "[output]\ntrajectory_step_min = 0\n[integrator]\n" + integrator_lines;
  const lunar::LunarCampaign c = lunar::parse_lunar_campaign(text, "maintained-6-days.toml");
  const lunar::LunarModels m(c, io::DataPath());
  return lunar::fly_sample(c, m, 0);
}

// Cartesian state (r, v) of Keplerian elements for mu = 1 (normalized test orbits).
inline Eigen::Matrix<double, 6, 1> state_of(const models::KeplerElements& el) {
  models::Vec3 r, v;
  models::kepler_to_cartesian(el, 1.0, r, v);
  Eigen::Matrix<double, 6, 1> y;
  y << r, v;
  return y;
}

inline std::filesystem::path temp_dir(const std::string& name) {
  auto p = std::filesystem::temp_directory_path() / ("perilune-test-" + name);
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

// A results file read back in the layout of the kind that wrote it (every row, pending too).
struct FileContents {
  io::ResultSchema schema;
  io::ResultsContents contents;
  std::vector<io::SampleRow> finals() const {
    std::vector<io::SampleRow> f;
    for (const auto& r : contents.rows)
      if (r.status != io::SampleStatus::kPending) f.push_back(r);
    return f;
  }
  double get(std::size_t row, const std::string& column) const { return contents.rows.at(row).get(schema, column); }
  const io::InputColumn& input(const std::string& name) const {
    for (const auto& c : contents.inputs)
      if (c.name == name) return c;
    throw std::out_of_range("no input " + name);
  }
};
inline FileContents read_file(const std::filesystem::path& p, bool trajectories = true) {
  const io::RootAttributes attrs = io::read_root_attributes(p);
  const campaigns::Campaign c = kinds::campaign_of_file(attrs, p);
  FileContents f;
  f.schema = c.kind->schema(c);
  f.contents = io::read_results(p, f.schema, trajectories);
  return f;
}

// Bitwise equality with NaN equal to NaN.
inline bool same_value(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }
// Element-wise same_value: an optional input key that was not given is NaN in both.
inline bool same_values(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (!same_value(a[k], b[k])) return false;
  return true;
}

}  // namespace perilune::testing
