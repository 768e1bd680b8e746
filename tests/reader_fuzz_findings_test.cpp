// The inputs the reader fuzz harnesses found (fuzz/regressions/), each read as the harness that
// found it reads it. Each of them made the process crash, or made AddressSanitizer report a read
// outside a buffer inside HDF5, before the reader refused it; now each is refused with an error
// that names the file, and the sanitizer runs of this suite (scripts/sanitizers asan) hold the
// reads to no report at all.
#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include "fuzz/read_results_as_commands_do.hpp"
#include "io/chebyshev_file.hpp"
#include "io/damaged_file.hpp"

namespace {

const std::filesystem::path kFindings = std::filesystem::path(PERILUNE_SOURCE_ROOT) / "fuzz" / "regressions";

// The message of what a read threw, or "" when it read the file.
template <class Read>
std::string refusal(Read&& read) {
  try {
    read();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// An attribute message whose length runs past its object header block: HDF5's H5Aexists copied
// 8 bytes past the block. The read runs in a probe child first; the file is refused.
TEST(ReaderFuzzFindings, De405AttributeOverreadIsRefused) {
  const auto file = kFindings / "de405-attribute-overread.h5";
  const std::string why = refusal([&] { (void)perilune::io::read_de405(file); });
  EXPECT_NE(why.find(file.string()), std::string::npos) << why;
}

// A damaged global-heap entry of the stored campaign: HDF5's H5HG_read copied 1.7 GB between
// overlapping ranges (a wild read). Refused by the string probe.
TEST(ReaderFuzzFindings, ResultsHeapCopyOverlapIsRefused) {
  const auto file = kFindings / "results-heap-copy-overlap.h5";
  const std::string why = refusal([&] { perilune::fuzzing::read_results_as_commands_do(file); });
  EXPECT_NE(why.find(file.string()), std::string::npos) << why;
}

// A heap reference of a string dataset whose length field claims 3.3 GB: HDF5 allocates that much
// for the conversion before it reads. Refused; where the probe bounds its child's memory (not
// under a sanitizer) the probe refuses it as damage, before the command's own read allocates.
TEST(ReaderFuzzFindings, ResultsStringLongerThanTheFileIsRefused) {
  const auto file = kFindings / "results-string-length-3gb.h5";
  const std::string why = refusal([&] { perilune::fuzzing::read_results_as_commands_do(file); });
  EXPECT_FALSE(why.empty());
  if (perilune::io::kProbeBoundsMemory) {
    EXPECT_NE(why.find(file.string()), std::string::npos) << why;
    EXPECT_NE(why.find("damaged"), std::string::npos) << why;
  }
}

}  // namespace
