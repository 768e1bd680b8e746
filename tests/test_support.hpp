#pragma once
// Helpers shared by the tests: the data path as a test sees it, and skipping when a data
// file is absent is NOT offered on purpose: CI has ../shared/data, so a missing file fails.
#include <filesystem>
#include <string>

#include "io/data_path.hpp"
#include "io/gravity_readers.hpp"
#include "models/orbital_elements.hpp"

namespace perilune::testing {

inline const models::GravityField& lp165p() {
  static const models::GravityField field = io::load_gravity_model("LP165P", io::DataPath());
  return field;
}

inline std::filesystem::path source_root() { return PERILUNE_SOURCE_ROOT; }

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

}  // namespace perilune::testing
