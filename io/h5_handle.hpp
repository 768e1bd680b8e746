#pragma once
// An HDF5 identifier closed by its own close function when it goes out of scope, so every
// early return or exception in a reader or writer releases what it opened. Move-only: a
// copy would close the same identifier twice.
#include <hdf5.h>

#include <stdexcept>
#include <string>
#include <utility>

#include "io/write_error.hpp"

namespace perilune::io {

class H5Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  H5Handle() = default;
  H5Handle(hid_t handle, Closer closer) : id(handle), close_(closer) {}
  H5Handle(const H5Handle&) = delete;
  H5Handle& operator=(const H5Handle&) = delete;
  H5Handle(H5Handle&& o) noexcept : id(std::exchange(o.id, -1)), close_(o.close_) {}
  H5Handle& operator=(H5Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id = std::exchange(o.id, -1);
      close_ = o.close_;
    }
    return *this;
  }
  ~H5Handle() { reset(); }

  void reset() {
    if (id >= 0 && close_) close_(id);
    id = -1;
  }
  bool valid() const { return id >= 0; }
  operator hid_t() const { return id; }  // NOLINT: an H5Handle is used where a hid_t is

  hid_t id = -1;

 private:
  Closer close_ = nullptr;
};

// The handle of an HDF5 call that must succeed, or std::runtime_error naming what failed.
inline H5Handle checked_handle(hid_t id, H5Handle::Closer closer, const std::string& what) {
  if (id < 0) {
    note_hdf5_failure();  // a writer turns this into a WriteError with the OS reason
    throw std::runtime_error("HDF5: " + what + " failed");
  }
  return H5Handle(id, closer);
}

}  // namespace perilune::io
