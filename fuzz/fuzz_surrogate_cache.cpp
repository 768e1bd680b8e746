// libFuzzer harness: the gravity-surrogate cache reader, as a campaign that uses the cache reads
// an entry. Any input must give the table (a matching key, every chunk's checksum passing) or
// nothing (the campaign rebuilds it); anything else is a finding.
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_file_support.hpp"
#include "io/surrogate_cache.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = perilune::fuzzing::write_input(data, size, ".h5");
  // The seed (fuzz/corpus/surrogate_cache/small.h5) holds a table of 4096 values under the key
  // "fuzz": the harness asks for that key and size, and for wrong sizes too.
  double max_error = 0.0;
  for (std::size_t count : {std::size_t{0}, std::size_t{1}, std::size_t{4096}})
    (void)perilune::io::read_surrogate_cache(path, "fuzz", count, max_error);
  return 0;
}
