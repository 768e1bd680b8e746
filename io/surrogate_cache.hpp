#pragma once
// On-disk cache of gravity surrogates (models/gravity_surrogate.hpp): one HDF5 file per
// (model file, degree, order, spec), named by a hash of that key, so every campaign on the
// machine that needs the same shell reuses one build. The file holds the node values
// (/values, float32) and the key in full (attribute "key"), checked on load: a hash
// collision or a stale format can only cause a rebuild, never a wrong field.
//
// Directory: [gravity] surrogate_cache, else $PERILUNE_CACHE, else $XDG_CACHE_HOME/perilune,
// else ~/.cache/perilune. Written to a temporary name of its own and renamed, so a crash or
// a second process building the same table never leaves a half-written entry behind. The
// values carry HDF5's Fletcher-32 checksum per 4 MB chunk: a truncated or corrupted entry
// (a flipped bit, a wrong size, a build cut short) fails to read and is rebuilt, never used.
// An unwritable cache directory costs a rebuild next run and one warning, not the run.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "models/gravity_field.hpp"
#include "models/gravity_surrogate.hpp"

namespace perilune::io {

std::filesystem::path default_surrogate_cache_dir();

// The cache file a surrogate of this field, kernel and spec lives in.
std::filesystem::path surrogate_cache_file(const std::filesystem::path& dir, const models::GravityField& field,
                                           const models::SphericalHarmonicGravity& exact,
                                           const models::SurrogateSpec& spec);

struct SurrogateLoad {
  std::unique_ptr<models::GravitySurrogate> surrogate;
  std::filesystem::path file;
  bool built = false;          // false: read from the cache
  double max_error_kms2 = 0.0;  // measured when it was built (random points in the shell)
  std::string warning;          // set when a build could not be stored (the reason and the file)
};

// Reads the surrogate from `dir` if present, else builds it (in parallel), measures its
// worst error at 20,000 random points of the shell and stores it. `monitor` sees the build's
// progress and may interrupt it (nothing is stored then).
SurrogateLoad load_or_build_surrogate(const std::filesystem::path& dir,
                                      const models::GravityField& field,
                                      const models::SphericalHarmonicGravity& exact,
                                      const models::SurrogateSpec& spec,
                                      const models::SurrogateBuildMonitor& monitor = {});

// The cached values of `file` when it holds the table of `key` with `count` values and every
// chunk passes its checksum; empty otherwise (absent, unreadable, another key, damaged). Its
// strings are read in a forked child first (io/crash_probe.hpp): an entry that crashes HDF5 is
// treated as absent, and rebuilt.
std::vector<float> read_surrogate_cache(const std::filesystem::path& file, const std::string& key, std::size_t count,
                                        double& max_error_kms2);

}  // namespace perilune::io
