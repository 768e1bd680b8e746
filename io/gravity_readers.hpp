#pragma once
// Readers for spherical-harmonic gravity model files, all fully normalized:
//   - GMAT .cof (the bundle's LP165P.cof): fixed columns, RECOEF [0,6), n [6,11), m [11,14),
//     C [14,38), S [38,59); header POTFIELD with GM (m^3/s^2) and radius (m).
//   - PDS SHADR .sha / .tab (jgl165p1.sha, gggrx_1200a_sha.tab): comma-separated header
//     "R_ref_km, GM_km3s2, sigma_GM, degree, order, normalization, ref_lon, ref_lat" then
//     records "n, m, C, S, sigma_C, sigma_S".
//   - ICGEM .gfc: key/value header up to end_of_head (radius, earth_gravity_constant,
//     max_degree, norm), then "gfc n m C S [sigma_C sigma_S]" records (SI units).
// Any malformed or truncated file raises GravityFileError with the file and line number.
#include <filesystem>
#include <stdexcept>
#include <string>

#include "io/data_path.hpp"
#include "models/gravity_field.hpp"

namespace perilune::io {

class GravityFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

models::GravityField read_gmat_cof(const std::filesystem::path& path);
models::GravityField read_shadr(const std::filesystem::path& path);
models::GravityField read_icgem_gfc(const std::filesystem::path& path);

// Chooses the reader by extension (.cof, .sha, .tab, .gfc).
models::GravityField read_gravity_file(const std::filesystem::path& path);

// Resolves a model name ("LP165P", "GRGM1200A") or a path through the data path and reads it.
models::GravityField load_gravity_model(const std::string& model, const DataPath& data);

// Writes a field as PDS SHADR text (sigmas written as zero), for conversion and tests.
void write_shadr(const models::GravityField& field, const std::filesystem::path& path);

}  // namespace perilune::io
