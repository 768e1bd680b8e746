#pragma once
// Where data files (gravity models, converted ephemerides) are found, in this order:
//   1. --data-dir DIR (the explicit directory given on the command line),
//   2. $PERILUNE_DATA,
//   3. <prefix>/share/perilune/data, where <prefix>/bin holds the running binary (an
//      installed Perilune: `cmake --install`, the .deb), when that folder exists,
//   4. <repo>/data,
//   5. <repo>/../shared/data (a data bundle checked out beside the repository).
// Inside each directory a name is tried as given and under the conventional sub-folders
// (gravity/, ephemerides/). A name with a '/' that exists as a path is used directly.
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace perilune::io {

class DataNotFound : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class DataPath {
 public:
  explicit DataPath(std::optional<std::filesystem::path> explicit_dir = std::nullopt);

  // Directories searched, in order (existing or not).
  const std::vector<std::filesystem::path>& directories() const { return dirs_; }

  // First existing file among `candidates` (file names) in the search order.
  std::optional<std::filesystem::path> find(const std::vector<std::string>& candidates) const;

  // Like find(), but throws DataNotFound naming every place looked at and `how_to_get`.
  std::filesystem::path require(const std::vector<std::string>& candidates,
                                const std::string& what, const std::string& how_to_get) const;

  // Where new data files (such as a converted ephemeris) are written: --data-dir if given,
  // else $PERILUNE_DATA, else <repo>/data.
  std::filesystem::path writable_dir() const;

 private:
  std::vector<std::filesystem::path> dirs_;
  std::optional<std::filesystem::path> explicit_;
};

// The repository root this binary was built from.
std::filesystem::path source_root();

// <prefix>/share/perilune/data for the running binary <prefix>/bin/<name> (from
// /proc/self/exe), existing or not; nullopt when the executable's path is unknown.
std::optional<std::filesystem::path> installed_data_dir();

}  // namespace perilune::io
