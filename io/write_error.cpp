#include "io/write_error.hpp"

#include <hdf5.h>

#include <cstdlib>
#include <cstring>

namespace perilune::io {
namespace {

thread_local int t_hdf5_errno = 0;

herr_t find_errno(unsigned, const H5E_error2_t* e, void* data) {
  int& out = *static_cast<int*>(data);
  if (out == 0 && e && e->desc) {
    if (const char* p = std::strstr(e->desc, "errno = ")) out = std::atoi(p + 8);
  }
  return 0;
}

}  // namespace

std::string describe_os_error(int err) {
  if (err == 0) return "unknown reason";
  const char* name = strerrorname_np(err);
  return std::string(std::strerror(err)) + (name ? std::string(" (") + name + ")" : std::string());
}

WriteError::WriteError(const std::filesystem::path& file, int os_error, const std::string& doing)
    : std::runtime_error("cannot write " + file.string() + ": " + describe_os_error(os_error) + " (" + doing + ")"),
      file_(file),
      os_error_(os_error) {}

std::string WriteError::reason() const { return describe_os_error(os_error_); }

void note_hdf5_failure() {
  int err = 0;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, find_errno, &err);
  if (err != 0) t_hdf5_errno = err;
}

void skip_hdf5_exit_handler() { H5dont_atexit(); }

int take_hdf5_os_error() {
  const int e = t_hdf5_errno;
  t_hdf5_errno = 0;
  return e;
}

}  // namespace perilune::io
