#include "io/chebyshev_file.hpp"

#include <hdf5.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/crash_probe.hpp"
#include "io/h5_handle.hpp"

namespace perilune::io {
namespace {

double read_attr_double(hid_t obj, const char* name, const std::string& file) {
  if (H5Aexists(obj, name) <= 0) throw std::runtime_error(file + ": missing attribute '" + name + "'");
  H5Handle a{H5Aopen(obj, name, H5P_DEFAULT), H5Aclose};
  double v = 0;
  if (H5Aread(a.id, H5T_NATIVE_DOUBLE, &v) < 0) throw std::runtime_error(file + ": cannot read attribute '" + name + "'");
  if (!std::isfinite(v)) throw std::runtime_error(file + ": attribute '" + std::string(name) + "' is not a finite number");
  return v;
}

// A count attribute: a whole number in [1, most] (DE405 has 1 to 8 sub-intervals and at most
// 14 coefficients per record, about 2,300 records a century).
int read_attr_count(hid_t obj, const char* name, const std::string& file, int most) {
  const double v = read_attr_double(obj, name, file);
  if (!(v >= 1 && v <= most) || v != std::floor(v))
    throw std::runtime_error(file + ": attribute '" + std::string(name) + "' must be a whole number in [1, " + std::to_string(most) + "]");
  return static_cast<int>(v);
}

models::ChebyshevBody read_body(hid_t file, const char* name, int n_records, const std::string& path) {
  if (H5Lexists(file, name, H5P_DEFAULT) <= 0) throw std::runtime_error(path + ": missing dataset '/" + name + "'");
  H5Handle ds{H5Dopen2(file, name, H5P_DEFAULT), H5Dclose};
  models::ChebyshevBody b;
  b.n_sub = read_attr_count(ds.id, "n_sub", path, 64);
  b.n_coef = read_attr_count(ds.id, "n_coef", path, 64);
  b.n_components = 3;
  H5Handle sp{H5Dget_space(ds.id), H5Sclose};
  hsize_t dims[4] = {0, 0, 0, 0};
  if (H5Sget_simple_extent_ndims(sp.id) != 4) throw std::runtime_error(path + ": /" + std::string(name) + " must be 4-D");
  H5Sget_simple_extent_dims(sp.id, dims, nullptr);
  if (static_cast<int>(dims[0]) != n_records || static_cast<int>(dims[1]) != b.n_sub || dims[2] != 3 ||
      static_cast<int>(dims[3]) != b.n_coef) {
    throw std::runtime_error(path + ": /" + std::string(name) + " has a shape inconsistent with its attributes");
  }
  // DE405 over its 1599-2201 span is under a million values per body; a header claiming more than
  // 5e7 (400 MB) is damaged, and is refused before the allocation.
  if (static_cast<double>(dims[0]) * static_cast<double>(dims[1]) * static_cast<double>(dims[2]) * static_cast<double>(dims[3]) > 5e7)
    throw std::runtime_error(path + ": /" + std::string(name) + " claims more than 5e7 coefficients");
  b.coef.resize(dims[0] * dims[1] * dims[2] * dims[3]);
  if (H5Dread(ds.id, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, b.coef.data()) < 0) {
    throw std::runtime_error(path + ": cannot read /" + std::string(name));
  }
  for (std::size_t k = 0; k < b.coef.size(); ++k)
    if (!std::isfinite(b.coef[k]))
      throw std::runtime_error(path + ": /" + std::string(name) + " record " + std::to_string(k / (dims[1] * dims[2] * dims[3])) +
                               " holds a coefficient that is not a finite number");
  return b;
}

std::shared_ptr<const models::De405Data> read_unprobed(const std::filesystem::path& path) {
  const std::string p = path.string();
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  H5Handle f{H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
  if (f.id < 0) throw std::runtime_error(p + ": not a readable HDF5 file");
  auto d = std::make_shared<models::De405Data>();
  d->jd_start = read_attr_double(f.id, "jd_start", p);
  d->record_days = read_attr_double(f.id, "record_days", p);
  d->n_records = read_attr_count(f.id, "n_records", p, 1000000);
  if (!(d->record_days > 0)) throw std::runtime_error(p + ": attribute 'record_days' must be > 0");
  d->emrat = read_attr_double(f.id, "emrat", p);
  d->au_km = read_attr_double(f.id, "au_km", p);
  d->moon = read_body(f.id, "moon", d->n_records, p);
  d->emb = read_body(f.id, "emb", d->n_records, p);
  d->sun = read_body(f.id, "sun", d->n_records, p);
  d->librations = read_body(f.id, "librations", d->n_records, p);
  d->source = p;
  return d;
}

}  // namespace

// HDF5 1.10 over-reads its own buffers on some damaged object headers (an attribute message
// whose length runs past its block: found by fuzz_de405), so the whole read runs once in a
// forked child first (io/crash_probe.hpp); a child that crashes refuses the file instead.
std::shared_ptr<const models::De405Data> read_de405(const std::filesystem::path& path) {
  probe_in_child(path, "the ephemeris", [&] { (void)read_unprobed(path); });
  return read_unprobed(path);
}

std::shared_ptr<const models::De405Data> load_de405(const DataPath& data) {
  const auto path = data.require(
      {kDe405FileName}, "DE405 ephemeris",
      "Convert it once from Debian's casacore-data-jpl-de405 with tools/convert-de405 "
      "(needs python3-casacore; scripts/install-deps installs both), or use "
      "[perturbations] ephemeris = \"erfa\" and orientation = \"iau2009\".");
  return read_de405(path);
}

}  // namespace perilune::io
