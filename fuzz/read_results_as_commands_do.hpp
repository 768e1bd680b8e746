#pragma once
// A results file read the way `perilune summary`, `merge` and `--resume` read it: the crash probe
// of its strings (io/crash_probe.hpp), its root attributes and stored campaign, then every row
// block (the first 100,000 rows). Returns normally or throws a std::runtime_error (DamagedFile,
// UnreadableRows, a CampaignError); a crash is a defect. Used by the fuzz_results harness and by
// the regression test of its findings (tests/reader_fuzz_findings_test.cpp).
#include <algorithm>
#include <cstddef>
#include <filesystem>

#include "io/crash_probe.hpp"
#include "io/results_file.hpp"
#include "kinds/registry.hpp"

namespace perilune::fuzzing {

inline void read_results_as_commands_do(const std::filesystem::path& path) {
  io::refuse_if_strings_crash(path);
  const campaigns::Campaign c = kinds::campaign_of_file(io::read_root_attributes(path), path);
  const io::ResultSchema schema = c.kind->schema(c);
  const io::ResultsReader reader(path, schema);
  const std::size_t n = reader.n_samples();
  for (std::size_t b = 0; b < n && b < 100000; b += 4096) (void)reader.rows(b, std::min(n, b + 4096), true);
}

}  // namespace perilune::fuzzing
