// libFuzzer harness: a results file as `perilune summary`, `merge` and `--resume` read it
// (mutating real small files; fuzz/read_results_as_commands_do.hpp). Any input must be read or
// refused with a std::runtime_error; a crash of this process, a sanitizer report in it or runaway
// memory is a finding. (A crash inside the probe's child is the protection working, not a finding.)
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "fuzz/fuzz_file_support.hpp"
#include "fuzz/read_results_as_commands_do.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = perilune::fuzzing::write_input(data, size, ".h5");
  try {
    perilune::fuzzing::read_results_as_commands_do(path);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
