#pragma once
// An HDF5 identifier closed by its own close function when it goes out of scope, so every
// early return or exception in a reader or writer releases what it opened.
#include <hdf5.h>

namespace perilune::io {

struct H5Handle {
  hid_t id;
  herr_t (*close)(hid_t);
  ~H5Handle() {
    if (id >= 0) close(id);
  }
};

}  // namespace perilune::io
