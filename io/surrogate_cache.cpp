#include "io/surrogate_cache.hpp"

#include "io/crash_probe.hpp"

#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <stdexcept>
#include <utility>
#include <system_error>
#include <vector>

#include "io/h5_handle.hpp"
#include "io/sha256.hpp"
#include "io/write_error.hpp"

namespace perilune::io {
namespace fs = std::filesystem;
namespace {

// Format 2: /values chunked with a Fletcher-32 checksum per chunk (format 1 had none, so a
// flipped bit went unnoticed; its files have another key and are never read).
constexpr const char* kFormat = "perilune-gravity-surrogate 2";
constexpr hsize_t kChunkFloats = 1 << 20;  // 4 MB chunks: each read checks its checksum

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
    // Only a checksummed table is trusted: H5Dread fails on a chunk whose Fletcher-32 does not
    // match (a flipped bit, a torn write), and a truncated file fails to open or to read.
    H5Handle dcpl{H5Dget_create_plist(ds.id), H5Pclose};
    bool checksummed = false;
    for (int k = 0; k < H5Pget_nfilters(dcpl.id); ++k) {
      unsigned flags = 0;
      std::size_t n_values = 0;
      unsigned filter_config = 0;
      checksummed |= H5Pget_filter2(dcpl.id, static_cast<unsigned>(k), &flags, &n_values, nullptr, 0, nullptr, &filter_config) ==
                     H5Z_FILTER_FLETCHER32;
    }
    if (!checksummed) return {};
    std::vector<float> v(count);
    if (H5Dread(ds.id, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) return {};
    return v;
  }
  H5E_END_TRY;
}

// A temporary name no other process or thread uses: two builds of the same table at once each
// write their own file, and the last rename wins with a complete table either way.
fs::path temporary_name(const fs::path& file) {
  static std::atomic<unsigned> counter{0};
  return file.string() + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter.fetch_add(1));
}

// Writes the table to `tmp`; every HDF5 step checked, the close (which flushes) included.
void write_file(const fs::path& tmp, const std::string& key, const models::GravitySurrogate& s, double max_error) {
  auto fail = [&](const char* what) {
    note_hdf5_failure();
    throw WriteError(tmp, take_hdf5_os_error(), std::string("write the gravity surrogate cache: ") + what);
  };
  H5Handle f{H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose};
  if (f.id < 0) fail("create");
  try {
    write_string_attr(f.id, "format", kFormat);
    write_string_attr(f.id, "key", key);
    write_double_attr(f.id, "max_error_kms2", max_error);
    write_double_attr(f.id, "build_seconds", s.build_seconds);
  } catch (const std::runtime_error&) {
    fail("attributes");
  }
  {
    const hsize_t n = s.value_count();
    const hsize_t chunk = std::max<hsize_t>(1, std::min(n, kChunkFloats));
    H5Handle sp{H5Screate_simple(1, &n, nullptr), H5Sclose};
    H5Handle dcpl{H5Pcreate(H5P_DATASET_CREATE), H5Pclose};
    if (H5Pset_chunk(dcpl.id, 1, &chunk) < 0 || H5Pset_fletcher32(dcpl.id) < 0) fail("checksum filter");
    H5Handle ds{H5Dcreate2(f.id, "values", H5T_IEEE_F32LE, sp.id, H5P_DEFAULT, dcpl.id, H5P_DEFAULT), H5Dclose};
    if (ds.id < 0 || H5Dwrite(ds.id, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, s.values()) < 0) fail("values");
    if (H5Dclose(std::exchange(ds.id, -1)) < 0) fail("values");
  }
  if (H5Fclose(std::exchange(f.id, -1)) < 0) fail("close");
}

void write(const fs::path& file, const std::string& key, const models::GravitySurrogate& s, double max_error) {
  std::error_code ec;
  fs::create_directories(file.parent_path(), ec);
  if (ec) throw WriteError(file.parent_path(), ec.value(), "create the gravity surrogate cache directory");
  const fs::path tmp = temporary_name(file);
  try {
    write_file(tmp, key, s, max_error);
    fs::rename(tmp, file);  // atomic: readers see the old entry, none, or the whole new one
  } catch (const fs::filesystem_error& e) {
    fs::remove(tmp, ec);
    throw WriteError(file, e.code().value(), "rename the gravity surrogate cache file into place");
  } catch (...) {
    fs::remove(tmp, ec);
    throw;
  }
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

std::vector<float> read_surrogate_cache(const fs::path& file, const std::string& key, std::size_t count, double& max_error_kms2) {
  if (!fs::exists(file)) return {};
  if (!survives_in_child([&] {
        double e = 0.0;
        (void)try_read(file, key, 0, e);  // the attributes (the key is a string) and the header
      }))
    return {};
  return try_read(file, key, count, max_error_kms2);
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
  std::vector<float> v = read_surrogate_cache(out.file, key, count, out.max_error_kms2);
  if (!v.empty()) {
    out.surrogate = std::make_unique<models::GravitySurrogate>(exact, spec, std::move(v));
    return out;
  }
  out.surrogate = std::make_unique<models::GravitySurrogate>(exact, spec, monitor);
  out.built = true;
  out.max_error_kms2 = out.surrogate->max_error(20000, 1);
  try {
    write(out.file, key, *out.surrogate, out.max_error_kms2);
  } catch (const WriteError& e) {
    // An unwritable cache (read-only, full, over quota) costs a rebuild next time, not this run.
    out.warning = "gravity surrogate not cached: " + std::string(e.what()) +
                  "; this run uses it from memory and the next run builds it again (set [gravity] surrogate_cache "
                  "or $PERILUNE_CACHE to a writable directory)";
  }
  return out;
}

}  // namespace perilune::io
