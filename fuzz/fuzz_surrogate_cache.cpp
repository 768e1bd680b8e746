// libFuzzer harness: the gravity-surrogate cache reader, as a campaign that uses the cache reads
// an entry. Any input must give the table (a matching key, every chunk's checksum passing) or
// nothing (the campaign rebuilds it); anything else is a finding.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_file_support.hpp"
#include "io/surrogate_cache.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = perilune::fuzzing::write_input(data, size, ".h5");
  // The seed corpus's entries hold small tables; the harness asks for their key and size as
  // written by scripts/fuzz (attribute "key" of the seed), and for a wrong size too.
  double max_error = 0.0;
  for (std::size_t count : {std::size_t{0}, std::size_t{1}, std::size_t{1 << 16}})
    (void)perilune::io::read_surrogate_cache(path, "fuzz", count, max_error);
  return 0;
}
