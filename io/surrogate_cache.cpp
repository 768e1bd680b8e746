#include "io/surrogate_cache.hpp"

#include <hdf5.h>
#include <unistd.h>

#include <cstdlib>
#include <stdexcept>
#include <system_error>
#include <vector>

#include "io/h5_handle.hpp"
#include "io/sha256.hpp"

namespace perilune::io {
namespace fs = std::filesystem;
namespace {

constexpr const char* kFormat = "perilune-gravity-surrogate 1";

std::string cache_key(const models::GravityField& field, const models::SphericalHarmonicGravity& exact,
                      const models::SurrogateSpec& spec) {
  return std::string(kFormat) + "; model " + field.name + " sha256 " + field.sha256 + "; degree " +
         std::to_string(exact.degree()) + " order " + std::to_string(exact.order()) + "; " + spec.describe();
}

void write_string_attr(hid_t obj, const char* name, const std::string& v) {
  H5Handle t{H5Tcopy(H5T_C_S1), H5Tclose};
  H5Tset_size(t.id, v.size() + 1);
  H5Handle sp{H5Screate(H5S_SCALAR), H5Sclose};
  H5Handle a{H5Acreate2(obj, name, t.id, sp.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
  if (a.id < 0 || H5Awrite(a.id, t.id, v.c_str()) < 0) throw std::runtime_error(std::string("cannot write attribute ") + name);
}

void write_double_attr(hid_t obj, const char* name, double v) {
  H5Handle sp{H5Screate(H5S_SCALAR), H5Sclose};
  H5Handle a{H5Acreate2(obj, name, H5T_NATIVE_DOUBLE, sp.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
  if (a.id < 0 || H5Awrite(a.id, H5T_NATIVE_DOUBLE, &v) < 0) throw std::runtime_error(std::string("cannot write attribute ") + name);
}

std::string read_string_attr(hid_t obj, const char* name) {
  if (H5Aexists(obj, name) <= 0) return {};
  H5Handle a{H5Aopen(obj, name, H5P_DEFAULT), H5Aclose};
  H5Handle t{H5Aget_type(a.id), H5Tclose};
  std::string s(H5Tget_size(t.id), '\0');
  H5Handle mt{H5Tcopy(H5T_C_S1), H5Tclose};
  H5Tset_size(mt.id, s.size());
  if (H5Aread(a.id, mt.id, s.data()) < 0) return {};
  s.resize(s.find('\0') == std::string::npos ? s.size() : s.find('\0'));
  return s;
}

double read_double_attr(hid_t obj, const char* name) {
  if (H5Aexists(obj, name) <= 0) return -1.0;
  H5Handle a{H5Aopen(obj, name, H5P_DEFAULT), H5Aclose};
  double v = -1.0;
  H5Aread(a.id, H5T_NATIVE_DOUBLE, &v);
  return v;
}

// The cached values, or empty when the file is absent, unreadable or for another key.
std::vector<float> try_read(const fs::path& file, const std::string& key, std::size_t count, double& max_error) {
  if (!fs::exists(file)) return {};
  H5E_BEGIN_TRY {
    H5Handle f{H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
    if (f.id < 0 || read_string_attr(f.id, "key") != key) return {};
    max_error = read_double_attr(f.id, "max_error_kms2");
    H5Handle ds{H5Dopen2(f.id, "values", H5P_DEFAULT), H5Dclose};
    if (ds.id < 0) return {};
    H5Handle sp{H5Dget_space(ds.id), H5Sclose};
    if (H5Sget_simple_extent_npoints(sp.id) != static_cast<hssize_t>(count)) return {};
    std::vector<float> v(count);
    if (H5Dread(ds.id, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) return {};
    return v;
  }
  H5E_END_TRY;
}

void write(const fs::path& file, const std::string& key, const models::GravitySurrogate& s, double max_error) {
  fs::create_directories(file.parent_path());
  const fs::path tmp = file.string() + ".tmp." + std::to_string(::getpid());
  {
    H5Handle f{H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose};
    if (f.id < 0) throw std::runtime_error("cannot create gravity surrogate cache file " + tmp.string());
    write_string_attr(f.id, "format", kFormat);
    write_string_attr(f.id, "key", key);
    write_double_attr(f.id, "max_error_kms2", max_error);
    write_double_attr(f.id, "build_seconds", s.build_seconds);
    const hsize_t n = s.value_count();
    H5Handle sp{H5Screate_simple(1, &n, nullptr), H5Sclose};
    H5Handle ds{H5Dcreate2(f.id, "values", H5T_IEEE_F32LE, sp.id, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose};
    if (ds.id < 0 || H5Dwrite(ds.id, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, s.values()) < 0)
      throw std::runtime_error("cannot write gravity surrogate cache file " + tmp.string());
  }
  fs::rename(tmp, file);
}

}  // namespace

fs::path default_surrogate_cache_dir() {
  if (const char* d = std::getenv("PERILUNE_CACHE"); d && *d) return d;
  if (const char* d = std::getenv("XDG_CACHE_HOME"); d && *d) return fs::path(d) / "perilune";
  if (const char* d = std::getenv("HOME"); d && *d) return fs::path(d) / ".cache" / "perilune";
  return fs::temp_directory_path() / "perilune-cache";
}

fs::path surrogate_cache_file(const fs::path& dir, const models::GravityField& field,
                              const models::SphericalHarmonicGravity& exact, const models::SurrogateSpec& spec) {
  return dir / (field.name + "-" + std::to_string(exact.degree()) + "x" + std::to_string(exact.order()) + "-" +
                sha256_hex(cache_key(field, exact, spec)).substr(0, 16) + ".h5");
}

SurrogateLoad load_or_build_surrogate(const fs::path& dir, const models::GravityField& field,
                                      const models::SphericalHarmonicGravity& exact,
                                      const models::SurrogateSpec& spec,
                                      const models::SurrogateBuildMonitor& monitor) {
  const std::string key = cache_key(field, exact, spec);
  SurrogateLoad out;
  out.file = surrogate_cache_file(dir, field, exact, spec);
  std::size_t count = 0;
  models::GravitySurrogate::layout(spec, count);
  std::vector<float> v = try_read(out.file, key, count, out.max_error_kms2);
  if (!v.empty()) {
    out.surrogate = std::make_unique<models::GravitySurrogate>(exact, spec, std::move(v));
    return out;
  }
  out.surrogate = std::make_unique<models::GravitySurrogate>(exact, spec, monitor);
  out.built = true;
  out.max_error_kms2 = out.surrogate->max_error(20000, 1);
  try {
    write(out.file, key, *out.surrogate, out.max_error_kms2);
  } catch (const std::exception&) {
    // An unwritable cache costs a rebuild next time, not this run.
    std::error_code ec;
    fs::remove(out.file.string() + ".tmp." + std::to_string(::getpid()), ec);
  }
  return out;
}

}  // namespace perilune::io
