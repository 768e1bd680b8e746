#include "io/write_error.hpp"

#include <fcntl.h>
#include <hdf5.h>
#include <unistd.h>

#include <cerrno>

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

bool write_fully(int fd, const char* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

void write_text_file(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_CREAT | O_TRUNC | O_WRONLY | O_CLOEXEC, 0644);
  if (fd < 0) throw WriteError(path, errno, "create");
  if (!write_fully(fd, text.data(), text.size())) {
    const int err = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    throw WriteError(path, err, "write");
  }
  if (::close(fd) != 0 || ::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw WriteError(path, err, "close and rename");
  }
}

void skip_hdf5_exit_handler() { H5dont_atexit(); }

int take_hdf5_os_error() {
  const int e = t_hdf5_errno;
  t_hdf5_errno = 0;
  return e;
}

}  // namespace perilune::io
