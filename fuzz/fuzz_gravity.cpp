// libFuzzer harness: one gravity-file reader (chosen at build time by PERILUNE_FUZZ_EXT,
// "cof", "sha" or "gfc"). Any input must either read into a consistent field or raise one
// GravityFileError naming the file and line; anything else is a finding.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "io/gravity_readers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The readers take a path (they report file and line): write the input to a private file.
  static const std::string path = "/dev/shm/perilune-fuzz-" + std::to_string(getpid()) + "." PERILUNE_FUZZ_EXT;
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const perilune::models::GravityField f = perilune::io::read_gravity_file(path);
    // A field that reads must be usable: every coefficient up to its degree addressable.
    double sum = 0.0;
    for (int n = 0; n <= f.degree; ++n)
      for (int m = 0; m <= std::min(n, f.order); ++m) sum += f.c(n, m) + f.s(n, m);
    (void)sum;
  } catch (const perilune::io::GravityFileError&) {
  }
  return 0;
}
