#pragma once
// The campaign results file (HDF5, format_version 1; ../shared/spec/interface.md and
// docs/results-format.md).
//
// Every dataset is created up front, chunked, in a file with the latest library version
// bounds; then the file switches to SWMR mode so another process can open it with
// h5py.File(path, "r", swmr=True) and see every row whose status is no longer pending.
// Per-sample datasets share the dimension scale /sample; units attributes everywhere.
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "io/sample_row.hpp"

namespace perilune::io {

struct InputColumn {
  std::string name;  // e.g. "orbit_i_deg"
  std::string unit;
  std::vector<double> values;  // one per sample
};

// A dimension scale of /statistics and a dataset over such scales.
struct StatScale {
  std::string name;
  std::vector<double> values;
  std::string unit;
};
struct StatSpec {
  std::string name;
  std::string unit;
  std::vector<std::string> dims;  // StatScale names, outermost first
};

// A dataset fully known before the run (written before SWMR starts), e.g. /tuning/history.
struct FixedDataset {
  std::string group;  // e.g. "tuning"
  std::string name;
  std::string unit;
  std::string description;
  std::vector<std::size_t> dims;
  std::vector<double> values;  // row-major
};

struct ResultsLayout {
  std::map<std::string, std::string> string_attrs;  // root attributes
  std::map<std::string, double> number_attrs;
  std::size_t n_samples = 0;
  std::vector<InputColumn> inputs;
  std::vector<std::string> grid_axes;          // key names
  std::vector<std::vector<double>> grid_values;  // values per axis
  std::vector<std::vector<int>> grid_index;    // [sample][axis]
  std::vector<double> histogram_edges_km;      // n_bins + 1, -inf/+inf at the ends
  std::vector<std::string> trajectory_vars;
  std::vector<double> time_days;               // trajectory output times
  std::vector<StatScale> stat_scales;
  std::vector<StatSpec> stat_specs;
  std::vector<FixedDataset> fixed;
};

// Unit of a trajectory variable ("km", "deg", "1", ...).
std::string trajectory_unit(const std::string& var);

class ResultsWriter {
 public:
  // Creates `path` (which must not exist unless overwrite), writes layout and /inputs,
  // and starts SWMR. Throws std::runtime_error naming the path on failure.
  ResultsWriter(const std::filesystem::path& path, const ResultsLayout& layout, bool overwrite);
  ~ResultsWriter();
  ResultsWriter(const ResultsWriter&) = delete;
  ResultsWriter& operator=(const ResultsWriter&) = delete;

  // Writes a finished row's data; its status becomes visible at the next checkpoint().
  void write(const SampleRow& row);
  // Makes every row written so far final for readers: data flushed first, then statuses.
  void checkpoint();
  // Fills /statistics datasets by name (values row-major over their dims).
  void write_statistics(const std::map<std::string, std::vector<double>>& values);
  // Checkpoints and closes.
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// What `perilune summary` prints, read back from a file.
struct ResultsSummary {
  std::map<std::string, std::string> attrs;
  std::size_t n_samples = 0;
  std::vector<std::string> input_names;
  std::vector<std::vector<double>> inputs;  // [column][sample]
  std::vector<int> status;
  std::map<std::string, std::vector<double>> results;  // scalar float columns
  std::vector<std::string> messages;
};
ResultsSummary read_results_summary(const std::filesystem::path& path);

// Everything needed to resume or merge: the root attributes and every final row (with its
// trajectory), read with SWMR-read so a file left by a killed writer is readable.
struct ResultsContents {
  std::map<std::string, std::string> attrs;
  std::size_t n_samples = 0;
  std::vector<SampleRow> rows;  // final rows only
};
ResultsContents read_results_rows(const std::filesystem::path& path);

}  // namespace perilune::io
