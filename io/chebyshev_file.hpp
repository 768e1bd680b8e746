#pragma once
// The converted DE405 ephemeris: an HDF5 file of JPL Chebyshev records, written once by
// tools/convert-de405 from Debian's casacore table and read here. Layout (docs/models.md):
//   /            attrs format = "perilune-de405", jd_start (TDB), record_days, n_records,
//                emrat, au_km, source
//   /moon        float64 [n_records, n_sub, 3, n_coef]  geocentric Moon, km
//   /emb         ... Earth-Moon barycentre, barycentric, km
//   /sun         ... Sun, barycentric, km
//   /librations  ... lunar Euler angles phi, theta, psi, rad
//   each with attrs n_sub, n_coef.
#include <filesystem>
#include <memory>

#include "io/data_path.hpp"
#include "models/ephemeris.hpp"

namespace perilune::io {

inline constexpr const char* kDe405FileName = "de405.h5";

std::shared_ptr<const models::De405Data> read_de405(const std::filesystem::path& path);
std::shared_ptr<const models::De405Data> load_de405(const DataPath& data);

}  // namespace perilune::io
