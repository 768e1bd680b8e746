// libFuzzer harness: the row journal reader, as --resume reads a journal. Any input must give
// its whole records (decoded rows) and stop at the first damaged one, or raise one
// std::runtime_error for a header that is not a journal's; anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "fuzz/fuzz_file_support.hpp"
#include "io/row_journal.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = perilune::fuzzing::write_input(data, size, ".journal");
  try {
    const perilune::io::JournalContents j = perilune::io::read_journal(path);
    std::size_t values = 0;
    for (const perilune::io::SampleRow& r : j.rows) values += r.values.size() + r.message.size();
    (void)values;
  } catch (const std::runtime_error&) {
  }
  return 0;
}
