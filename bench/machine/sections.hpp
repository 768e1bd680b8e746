#pragma once
// The sections of `perilune bench`, each printing its figures to `out` and adding its keys to
// the JSON report `j` (docs/performance.md, "perilune bench", lists the keys).
#include <nlohmann/json.hpp>

#include <filesystem>
#include <iosfwd>

#include "io/data_path.hpp"
#include "models/gravity_field.hpp"

namespace perilune::machine_bench {

// The exact kernel and GeographicLib's at degree 20/50/100/165, ns per evaluation and the ratio
// from interleaved repeats; returns Perilune's ns at degree 165.
double gravity_section(const models::GravityField& field, bool quick, std::ostream& out, nlohmann::json& j);
// The degree-165 kernel's GFLOP/s against the core's measured FMA peak, and its block width:
// the widest the CPU runs against 4 lanes, speed and bit-identity.
void kernel_peak_section(const models::GravityField& field, double ns_165, bool quick, std::ostream& out,
                         nlohmann::json& j);
// Simulated days per core-second, one uncontrolled orbit at degree 50 and 165.
void propagation_section(bool quick, const io::DataPath& data, std::ostream& out, nlohmann::json& j);
// Core-seconds per maintained day, stormer_thrust against RKF7(8) on one cell, interleaved.
void maintained_section(bool quick, const io::DataPath& data, std::ostream& out, nlohmann::json& j);
// Samples per minute and parallel efficiency at 1..all threads (files in dir).
void campaign_section(bool quick, const io::DataPath& data, const std::filesystem::path& dir, std::ostream& out,
                      nlohmann::json& j);
// The bench/ executables beside the perilune binary (integrator, surrogate, peer pipeline).
void executables_section(bool quick, const std::filesystem::path& dir, std::ostream& out, nlohmann::json& j);

}  // namespace perilune::machine_bench
