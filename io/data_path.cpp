#include "io/data_path.hpp"

#include <cstdlib>
#include <sstream>

namespace perilune::io {

namespace fs = std::filesystem;

fs::path source_root() { return fs::path(PERILUNE_SOURCE_ROOT); }

std::optional<fs::path> installed_data_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec || exe.empty()) return std::nullopt;
  return exe.parent_path().parent_path() / "share" / "perilune" / "data";
}

DataPath::DataPath(std::optional<fs::path> explicit_dir) : explicit_(std::move(explicit_dir)) {
  if (explicit_) dirs_.push_back(*explicit_);
  if (const char* env = std::getenv("PERILUNE_DATA"); env && *env) dirs_.emplace_back(env);
  if (auto installed = installed_data_dir(); installed && fs::is_directory(*installed)) dirs_.push_back(*installed);
  dirs_.push_back(source_root() / "data");
  dirs_.push_back((source_root() / ".." / "shared" / "data").lexically_normal());
}

std::optional<fs::path> DataPath::find(const std::vector<std::string>& candidates) const {
  for (const std::string& name : candidates) {
    const fs::path p(name);
    if (p.is_absolute() || name.find('/') != std::string::npos) {
      std::error_code ec;
      if (fs::is_regular_file(p, ec)) return p;
    }
  }
  static const char* kSubdirs[] = {"", "gravity", "ephemerides"};
  for (const fs::path& dir : dirs_) {
    for (const std::string& name : candidates) {
      for (const char* sub : kSubdirs) {
        const fs::path p = *sub ? dir / sub / name : dir / name;
        std::error_code ec;
        if (fs::is_regular_file(p, ec)) return p;
      }
    }
  }
  return std::nullopt;
}

fs::path DataPath::require(const std::vector<std::string>& candidates, const std::string& what,
                           const std::string& how_to_get) const {
  if (auto p = find(candidates)) return *p;
  std::ostringstream msg;
  msg << what << " not found: looked for";
  for (std::size_t i = 0; i < candidates.size(); ++i) msg << (i ? ", " : " ") << candidates[i];
  msg << " in";
  for (const fs::path& d : dirs_) msg << "\n  " << d.string() << " (and its gravity/, ephemerides/)";
  msg << "\n" << how_to_get;
  throw DataNotFound(msg.str());
}

fs::path DataPath::writable_dir() const {
  if (explicit_) return *explicit_;
  if (const char* env = std::getenv("PERILUNE_DATA"); env && *env) return fs::path(env);
  return source_root() / "data";
}

}  // namespace perilune::io
