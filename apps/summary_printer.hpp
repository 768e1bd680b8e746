#pragma once
// Human-readable table of a results file (`perilune summary`).
#include <filesystem>
#include <iosfwd>

namespace perilune::apps {

void print_summary(const std::filesystem::path& file, std::ostream& out, std::size_t max_rows = 40);

}  // namespace perilune::apps
