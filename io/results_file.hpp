#pragma once
// The campaign results file (HDF5, format_version 2; ../shared/spec/interface.md and
// docs/reference/results-file.md). Its /results and /trajectories datasets come from the mission
// kind's io::ResultSchema; nothing here names a kind's quantity.
//
// Every dataset is created up front, chunked, in a file with the latest library version
// bounds; then the file switches to SWMR mode so another process can open it with
// h5py.File(path, "r", swmr=True) and see every row whose status is no longer pending.
// Per-sample datasets share the dimension scale /sample; units attributes everywhere.
//
// Format 2 = format 1 plus /results/stop_event (which event ended each sample), the root
// attribute `kind`, and a description attribute on every /results column. Files of
// format 1 read as format 2 with stop_event "" and kind "lunar".
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "io/result_schema.hpp"
#include "io/sample_row.hpp"

namespace perilune::io {

constexpr int kResultsFormatVersion = 2;

struct InputColumn {
  std::string name;  // e.g. "orbit_i_deg"
  std::string unit;
  std::vector<double> values;  // one per sample
  std::string dispersion;      // the key's [dispersion] distribution as the campaign gave it ("" when not dispersed)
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
  // Names of the dimensions (index scales in the group, for netCDF readers); empty or ""
  // entries take "row" for the leading axis and "<name>_dim<k>" for the others.
  std::vector<std::string> dim_names = {};
};

// A group an analysis of the campaign owns (e.g. /sensitivity, campaigns/sensitivity.cpp):
// attributes, int32 datasets over /sample written at creation, and one subgroup per analysed
// column with datasets over the /statistics grid scales (none without a grid), some of them
// also over a string dimension scale of its own (`labels`). Each subgroup holds its own copies
// of the scales, so xarray.open_dataset(group="<group>/<subgroup>") shows them as coordinates.
// The subgroups' datasets are NaN until write_statistics fills them, by the key
// "<group>/<subgroup>/<dataset>". A merge or resume remakes the group from its layout.
struct AnalysisGroupLayout {
  struct PerSample {
    std::string name, description;
    std::vector<std::int32_t> values;  // one per sample
  };
  struct Subgroup {
    std::string name, unit;  // unit: of the analysed column (for the grid datasets that have it)
  };
  std::string name;
  std::map<std::string, std::string> string_attrs;
  std::map<std::string, double> number_attrs;
  std::vector<PerSample> per_sample;
  std::string label_scale, label_description;  // the string scale in each subgroup
  std::vector<std::string> labels;
  std::vector<Subgroup> subgroups;
  std::vector<std::string> grid_dims;           // /statistics scale names, outermost first
  std::vector<std::string> labelled_datasets;   // per subgroup, over [grid dims..., label], unit 1
  // Per subgroup, over [grid dims...]: (name, true when it has the subgroup's unit, else unit 1).
  std::vector<std::pair<std::string, bool>> grid_datasets;
};

struct ResultsLayout {
  std::map<std::string, std::string> string_attrs;  // root attributes
  std::map<std::string, double> number_attrs;
  std::size_t n_samples = 0;
  std::vector<InputColumn> inputs;
  std::vector<std::string> grid_axes;          // key names
  std::vector<std::vector<int>> grid_index;    // [sample][axis] (or from input_rows)
  // When set: fills samples [begin, end) of every input column whose `values` are empty
  // (inputs[column][k - begin], in `inputs` order) and of grid_index ([k - begin][axis];
  // one zero column without axes), so the writer creates /inputs block by block.
  std::function<void(std::size_t begin, std::size_t end, std::vector<std::vector<double>>& inputs,
                     std::vector<std::int32_t>& grid_index)>
      input_rows;
  ResultSchema schema;                         // the kind's columns
  std::vector<std::string> trajectory_vars;    // the campaign's choice among schema.trajectory
  std::vector<double> time_days;               // trajectory output times
  std::vector<StatScale> stat_scales;
  std::vector<StatSpec> stat_specs;
  std::vector<FixedDataset> fixed;
  bool status_skipped = false;  // the status enum has "skipped" (grid refinement)
  std::vector<AnalysisGroupLayout> analysis_groups;
};

class ResultsWriter {
 public:
  // Creates `path` (which must not exist unless overwrite), writes layout and /inputs,
  // and starts SWMR. Throws io::WriteError naming the path and the OS reason on failure.
  ResultsWriter(const std::filesystem::path& path, const ResultsLayout& layout, bool overwrite);
  ~ResultsWriter();
  ResultsWriter(const ResultsWriter&) = delete;
  ResultsWriter& operator=(const ResultsWriter&) = delete;

  // Every method below throws io::WriteError (io/write_error.hpp) when a write fails; the
  // writer then writes nothing more, and close() only releases the file.
  //
  // Writes a finished row's data; its status becomes visible at the next checkpoint().
  void write(const SampleRow& row);
  // Makes every row written so far final for readers: data stored and flushed first, then
  // statuses. Rows are buffered until then and stored as blocks (one HDF5 call per dataset).
  void checkpoint();
  // The stored statuses and scalar values (row-major [row][schema row width]) of rows
  // [begin, end), read back for statistics computed in blocks (after a checkpoint).
  std::vector<std::int8_t> read_statuses(std::size_t begin, std::size_t end);
  std::vector<double> read_values(std::size_t begin, std::size_t end);
  std::vector<double> read_column(const std::string& name, std::size_t begin, std::size_t end);  // [row][width]
  // Fills /statistics datasets by name (values row-major over their dims), and the analysis
  // groups' datasets by their path ("<group>/<subgroup>/<dataset>").
  void write_statistics(const std::map<std::string, std::vector<double>>& values);
  // Checkpoints and closes.
  void close();
  // After a failure elsewhere (the row journal): write nothing more; close() only releases.
  void abandon();

 private:
  struct Impl;
  static void store_pending(Impl& I);
  std::unique_ptr<Impl> impl_;
};

// The root attributes of a results file, as text (numbers with %.17g), string and numeric
// ones also kept apart so a merge can write them back with their types. Throws
// std::runtime_error naming the file when it is not a Perilune results file.
struct RootAttributes {
  std::map<std::string, std::string> text;
  std::map<std::string, std::string> strings;
  std::map<std::string, double> numbers;
  std::string get(const std::string& k) const {
    auto it = text.find(k);
    return it == text.end() ? std::string() : it->second;
  }
};
RootAttributes read_root_attributes(const std::filesystem::path& path);

// A results file read back in the layout of `schema` (a column the file lacks reads as its
// blank value: files of older formats). Opened as a SWMR reader when possible, so a file
// left by a killed writer is readable.
struct ResultsContents {
  RootAttributes attrs;
  std::size_t n_samples = 0;
  std::vector<InputColumn> inputs;   // /inputs/<key> in name order (grid_index excluded)
  std::vector<SampleRow> rows;       // every row (pending ones with status kPending)
  std::vector<FixedDataset> fixed;   // datasets of groups outside the standard layout (/tuning)
};
ResultsContents read_results(const std::filesystem::path& path, const ResultSchema& schema,
                             bool trajectories);

// A results file read in blocks of samples (summaries and statistics of 10^7-sample files
// without all rows in memory). Opened like read_results (SWMR reader when possible); a column
// the file lacks reads as its blank value.
class ResultsReader {
 public:
  ResultsReader(const std::filesystem::path& path, const ResultSchema& schema);
  ~ResultsReader();
  ResultsReader(const ResultsReader&) = delete;
  ResultsReader& operator=(const ResultsReader&) = delete;
  const RootAttributes& attrs() const;
  std::size_t n_samples() const;
  std::vector<std::string> input_names() const;  // /inputs/<key> in name order (grid_index excluded)
  std::vector<double> input(const std::string& name, std::size_t begin, std::size_t end) const;
  std::vector<std::int8_t> statuses(std::size_t begin, std::size_t end) const;
  std::vector<double> column(const std::string& name, std::size_t begin, std::size_t end) const;  // [row][width]
  std::vector<double> values(std::size_t begin, std::size_t end) const;  // [row][schema row width]
  std::vector<double> wall_seconds(std::size_t begin, std::size_t end) const;
  std::vector<std::string> messages(std::size_t begin, std::size_t end) const;
  // Whole rows [begin, end) as read_results gives them (trajectories in the file's order).
  std::vector<SampleRow> rows(std::size_t begin, std::size_t end, bool trajectories) const;
  std::vector<FixedDataset> fixed() const;  // datasets of groups outside the standard layout

 private:
  std::vector<std::string> strings(const std::string& name, std::size_t length, std::size_t begin, std::size_t end) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// An analysis group of a results file (empty when the file has none of that name): the labels
// of its string scale `label_scale`, its subgroups and every float dataset keyed
// "<subgroup>/<dataset>", row-major over its dimensions.
struct AnalysisGroupContents {
  std::vector<std::string> labels;
  std::vector<std::string> subgroups;
  std::map<std::string, std::vector<double>> values;
};
AnalysisGroupContents read_analysis_group(const std::filesystem::path& path, const std::string& group, const std::string& label_scale);

// An analysis table added to a finished results file (e.g. /periodic_orbits from a
// Poincare map): 1-D columns of one length, numbers or strings, plus optional arrays (orbit
// paths for plots). The group is replaced if it exists and marked as a table, so resume and
// merge leave it alone and `perilune summary` prints it.
struct TableColumn {
  std::string name, unit, description;
  bool is_string = false;
  std::vector<double> values;
  std::vector<std::string> strings;
};
// Attributes of a table's group: strings, and numbers (a scalar attribute when one value).
struct TableAttributes {
  std::map<std::string, std::string> strings;
  std::map<std::string, std::vector<double>> numbers;
};
// The rows are dimension `row_dimension` (an index scale in the group).
void write_table(const std::filesystem::path& path, const std::string& group, const std::vector<TableColumn>& columns,
                 const std::vector<FixedDataset>& arrays = {}, const std::string& row_dimension = "row",
                 const TableAttributes& attributes = {});
// The attributes of a group of a results file (empty when the group is missing).
TableAttributes read_group_attributes(const std::filesystem::path& path, const std::string& group);
// A new HDF5 file (replaced if it exists) holding one such table and root attributes: the
// output of analysis commands that are not campaigns (perilune frozen).
void create_table_file(const std::filesystem::path& path, const std::string& group, const std::vector<TableColumn>& columns,
                       const std::map<std::string, std::string>& string_attrs, const std::map<std::string, double>& number_attrs);
// Every table group of a file with its 1-D columns, in creation order.
std::vector<std::pair<std::string, std::vector<TableColumn>>> read_tables(const std::filesystem::path& path);

}  // namespace perilune::io
