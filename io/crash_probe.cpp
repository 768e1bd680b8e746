#include "io/crash_probe.hpp"

#include <hdf5.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "io/damaged_file.hpp"
#include "io/results_file_internal.hpp"

#if PERILUNE_HAS_SANITIZER
#include <sanitizer/common_interface_defs.h>
#endif

namespace perilune::io {

namespace {

// How the child ends. Any other exit status is a crash too: a sanitizer that caught a wild read
// in the child exits with its own status (1 for AddressSanitizer), not by a signal.
constexpr int kChildReturned = 0, kChildThrew = 101, kChildFoundDamage = 102;

// The child may map 1 GiB more than the parent had: a damaged length field makes HDF5 allocate
// (and touch) what it claims, gigabytes, before it reads a byte, and the strings of a sound file
// need a small part of that. (Not under a sanitizer, whose shadow memory an address-space limit
// breaks.)
void limit_child_memory() {
#if !PERILUNE_HAS_SANITIZER
  std::ifstream statm("/proc/self/statm");
  unsigned long long pages = 0;
  if (!(statm >> pages)) return;
  const rlim_t bytes = static_cast<rlim_t>(pages) * static_cast<rlim_t>(sysconf(_SC_PAGESIZE)) + (rlim_t{1} << 30);
  const rlimit lim{bytes, bytes};
  setrlimit(RLIMIT_AS, &lim);
#endif
}

// How the child ended: `signal` is set for a crash by a signal, `status` for a crash by an exit
// status of its own (a sanitizer's report).
struct ChildEnd {
  enum Kind { kReturned, kThrew, kFoundDamage, kCrashed, kTimedOut } kind = kReturned;
  int signal = 0, status = 0;
};

ChildEnd run_in_child(const std::function<void()>& read, double limit_seconds) {
  const pid_t child = fork();
  if (child < 0) return {};  // no process to spare: the caller reads the file as it would have
  if (child == 0) {
    // The child: no exit handlers (HDF5's would close copies of the parent's open objects) and
    // default signal handling; its status says whether the read threw. Under a sanitizer, a
    // report in the child is the protection working: the fuzzer's death callback (which would
    // record the input as a finding of the parent) is taken away and the report goes nowhere.
#if PERILUNE_HAS_SANITIZER
    __sanitizer_set_death_callback(nullptr);
    if (const int null_fd = open("/dev/null", O_WRONLY); null_fd >= 0) dup2(null_fd, STDERR_FILENO);
#endif
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    limit_child_memory();
    int code = kChildReturned;
    try {
      read();
    } catch (const DamagedFile&) {
      code = kChildFoundDamage;
    } catch (...) {
      code = kChildThrew;
    }
    _exit(code);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(limit_seconds);
  int status = 0;
  while (true) {
    const pid_t done = waitpid(child, &status, WNOHANG);
    if (done == child) break;
    if (done < 0) return {};
    if (std::chrono::steady_clock::now() > deadline) {
      kill(child, SIGKILL);
      waitpid(child, &status, 0);
      return {ChildEnd::kTimedOut};
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  if (WIFSIGNALED(status)) return {ChildEnd::kCrashed, WTERMSIG(status)};
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : kChildReturned;
  if (code == kChildReturned) return {};
  if (code == kChildThrew) return {ChildEnd::kThrew};
  if (code == kChildFoundDamage) return {ChildEnd::kFoundDamage};
  return {ChildEnd::kCrashed, 0, code};
}

}  // namespace

bool survives_in_child(const std::function<void()>& read, double limit_seconds) {
  const ChildEnd::Kind kind = run_in_child(read, limit_seconds).kind;
  return kind != ChildEnd::kCrashed && kind != ChildEnd::kTimedOut;
}

void probe_in_child(const std::filesystem::path& file, const std::string& what, const std::function<void()>& read,
                    double limit_seconds) {
  const ChildEnd end = run_in_child(read, limit_seconds);
  if (end.kind == ChildEnd::kTimedOut)
    throw DamagedFile(file, "reading " + what + " did not end within " + std::to_string(static_cast<int>(limit_seconds)) + " s");
  if (end.kind == ChildEnd::kCrashed && end.signal != 0)
    throw DamagedFile(file, "reading " + what + " crashes the HDF5 library (signal " + std::to_string(end.signal) + ", " +
                                strsignal(end.signal) + ")");
  if (end.kind == ChildEnd::kCrashed)
    throw DamagedFile(file, "reading " + what + " crashes the HDF5 library (exit status " + std::to_string(end.status) + ")");
  if (end.kind == ChildEnd::kFoundDamage) throw DamagedFile(file, "reading " + what + " finds sizes that do not fit in the file");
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

// Whether HDF5's error stack (of the call that just failed) says it could not allocate.
bool allocation_failed() {
  bool found = false;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_DOWNWARD,
      [](unsigned, const H5E_error2_t* e, void* out) -> herr_t {
        if (e->min_num == H5E_NOSPACE || e->min_num == H5E_CANTALLOC) *static_cast<bool*>(out) = true;
        return 0;
      },
      &found);
  return found;
}

// Variable-length strings of a dataset are allocated through this bound: no string of a file can
// be longer than the file, so a length that is (a damaged global heap entry) is damage, found
// before HDF5 allocates gigabytes for it.
struct StringBound {
  std::size_t file_bytes = 0;
  bool exceeded = false;           // a string longer than the file
  bool allocation_failed = false;  // HDF5 could not allocate what a string claims
};
void* bounded_alloc(std::size_t size, void* info) {
  auto* b = static_cast<StringBound*>(info);
  if (size > b->file_bytes) {
    b->exceeded = true;
    return nullptr;
  }
  return std::malloc(size);
}
void bounded_free(void* p, void*) { std::free(p); }

herr_t each_object(hid_t root, const char* name, const H5O_info_t* info, void* bound_ptr) {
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
  auto* bound = static_cast<StringBound*>(bound_ptr);
  H5Handle xfer = checked_handle(H5Pcreate(H5P_DATASET_XFER), H5Pclose, "transfer properties");
  detail::check(H5Pset_vlen_mem_manager(xfer, bounded_alloc, bound, bounded_free, nullptr), "bound string sizes");
  std::vector<char*> values(static_cast<std::size_t>(n), nullptr);
  if (H5Dread(obj, mem, H5S_ALL, H5S_ALL, xfer, values.data()) < 0) {
    bound->allocation_failed = allocation_failed();  // before a closing call clears the stack
    return -1;
  }
  H5Dvlen_reclaim(mem, space, xfer, values.data());
  return 0;
}

}  // namespace

void read_every_string(const std::filesystem::path& results_file) {
  const H5Handle f = detail::open_for_reading(results_file);
  StringBound bound;
  std::error_code ec;
  bound.file_bytes = static_cast<std::size_t>(std::filesystem::file_size(results_file, ec));
  const herr_t visited = H5Ovisit(f, H5_INDEX_NAME, H5_ITER_NATIVE, each_object, &bound);
  if (bound.exceeded)
    throw DamagedFile(results_file, "a variable-length string claims more bytes than the whole file holds");
  if (visited < 0 && bound.allocation_failed)
    throw DamagedFile(results_file, "a variable-length string claims more memory than reading a sound file needs");
  detail::check(visited, "read every string of " + results_file.string());
}

}  // namespace perilune::io
