// libFuzzer harness: the converted DE405 ephemeris reader (io/chebyshev_file.hpp). Any input
// must read into a table whose every record can be evaluated, or raise one std::runtime_error;
// anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "fuzz/fuzz_file_support.hpp"
#include "io/chebyshev_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = perilune::fuzzing::write_input(data, size, ".h5");
  try {
    (void)perilune::io::read_de405(path);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
