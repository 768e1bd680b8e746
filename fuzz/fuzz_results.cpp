// libFuzzer harness: a results file as `perilune summary`, `merge` and `--resume` read it
// (mutating real small files): the crash probe of its strings (io/crash_probe.hpp), its root
// attributes and stored campaign, then every row block and the statistics. Any input must be
// read or refused with a std::runtime_error (DamagedFile, UnreadableRows, a CampaignError);
// a crash of this process, a sanitizer report or runaway memory is a finding. (A crash inside
// the probe's child is the protection working, not a finding.)
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "fuzz/fuzz_file_support.hpp"
#include "io/crash_probe.hpp"
#include "io/results_file.hpp"
#include "kinds/registry.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = perilune::fuzzing::write_input(data, size, ".h5");
  try {
    perilune::io::refuse_if_strings_crash(path);
    const perilune::campaigns::Campaign c = perilune::kinds::campaign_of_file(perilune::io::read_root_attributes(path), path);
    const perilune::io::ResultSchema schema = c.kind->schema(c);
    const perilune::io::ResultsReader reader(path, schema);
    const std::size_t n = reader.n_samples();
    for (std::size_t b = 0; b < n && b < 100000; b += 4096) (void)reader.rows(b, std::min(n, b + 4096), true);
  } catch (const std::runtime_error&) {
  }
  return 0;
}
