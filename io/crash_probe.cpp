#include "io/crash_probe.hpp"

#include <hdf5.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "io/damaged_file.hpp"
#include "io/results_file_internal.hpp"

namespace perilune::io {

namespace {

// The child's end: 0 returned, 1 threw, -1 killed by signal `signal_out`, -2 over the limit.
int run_in_child(const std::function<void()>& read, double limit_seconds, int& signal_out) {
  const pid_t child = fork();
  if (child < 0) return 0;  // no process to spare: the caller reads the file as it would have
  if (child == 0) {
    // The child: no exit handlers (HDF5's would close copies of the parent's open objects) and
    // default signal handling; its status says whether the read threw.
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    int code = 0;
    try {
      read();
    } catch (...) {
      code = 1;
    }
    _exit(code);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(limit_seconds);
  int status = 0;
  while (true) {
    const pid_t done = waitpid(child, &status, WNOHANG);
    if (done == child) break;
    if (done < 0) return 0;
    if (std::chrono::steady_clock::now() > deadline) {
      kill(child, SIGKILL);
      waitpid(child, &status, 0);
      return -2;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (WIFSIGNALED(status)) {
    signal_out = WTERMSIG(status);
    return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 0;
}

}  // namespace

bool survives_in_child(const std::function<void()>& read, double limit_seconds) {
  int sig = 0;
  return run_in_child(read, limit_seconds, sig) >= 0;
}

void probe_in_child(const std::filesystem::path& file, const std::string& what, const std::function<void()>& read,
                    double limit_seconds) {
  int sig = 0;
  const int end = run_in_child(read, limit_seconds, sig);
  if (end == -2)
    throw DamagedFile(file, "reading " + what + " did not end within " + std::to_string(static_cast<int>(limit_seconds)) + " s");
  if (end == -1)
    throw DamagedFile(file, "reading " + what + " crashes the HDF5 library (signal " + std::to_string(sig) + ", " + strsignal(sig) + ")");
}

namespace {

void read_string_attribute(hid_t attr) {
  H5Handle type = checked_handle(H5Aget_type(attr), H5Tclose, "attribute type");
  if (H5Tget_class(type) != H5T_STRING) return;
  H5Handle space = checked_handle(H5Aget_space(attr), H5Sclose, "attribute space");
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  if (n <= 0) return;
  if (H5Tis_variable_str(type) > 0) {
    H5Handle mem = detail::variable_string_type();
    std::vector<char*> values(static_cast<std::size_t>(n), nullptr);
    detail::check(H5Aread(attr, mem, values.data()), "read a string attribute");
    H5Dvlen_reclaim(mem, space, H5P_DEFAULT, values.data());
  } else {
    std::vector<char> buf(static_cast<std::size_t>(n) * H5Tget_size(type));
    detail::check(H5Aread(attr, type, buf.data()), "read a string attribute");
  }
}

herr_t each_attribute(hid_t loc, const char* name, const H5A_info_t*, void*) {
  const hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
  if (a < 0) return -1;
  H5Handle attr(a, H5Aclose);
  read_string_attribute(attr);
  return 0;
}

herr_t each_object(hid_t root, const char* name, const H5O_info_t* info, void*) {
  const hid_t o = H5Oopen(root, name, H5P_DEFAULT);
  if (o < 0) return -1;
  H5Handle obj(o, H5Oclose);
  if (H5Aiterate2(obj, H5_INDEX_NAME, H5_ITER_NATIVE, nullptr, each_attribute, nullptr) < 0) return -1;
  if (info->type != H5O_TYPE_DATASET) return 0;
  H5Handle type = checked_handle(H5Dget_type(obj), H5Tclose, "dataset type");
  if (H5Tget_class(type) != H5T_STRING || H5Tis_variable_str(type) <= 0) return 0;
  H5Handle space = checked_handle(H5Dget_space(obj), H5Sclose, "dataset space");
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  if (n <= 0) return 0;
  H5Handle mem = detail::variable_string_type();
  std::vector<char*> values(static_cast<std::size_t>(n), nullptr);
  if (H5Dread(obj, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0) return -1;
  H5Dvlen_reclaim(mem, space, H5P_DEFAULT, values.data());
  return 0;
}

}  // namespace

void read_every_string(const std::filesystem::path& results_file) {
  const H5Handle f = detail::open_for_reading(results_file);
  detail::check(H5Ovisit(f, H5_INDEX_NAME, H5_ITER_NATIVE, each_object, nullptr), "read every string of " + results_file.string());
}

}  // namespace perilune::io
