#pragma once
// The table of result columns and trajectory variables a mission kind produces: the one
// place a column is declared. The HDF5 writer and reader, merge, resume, `perilune summary`,
// the statistics and the docs' column list are all derived from it, so adding a column is
// one line in a kind's table.
//
// A row (io::SampleRow) carries the column values in table order, each column `width`
// doubles wide (1 for a scalar); the writer stores each as its declared HDF5 type
// (float64, int32, int64 - integers up to 2^53 are exact in a double).
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace perilune::io {

enum class ColumnType { kFloat64, kInt32, kInt64 };

// A second dimension shared by [n, width] columns: a dimension scale of the file, at the root
// or in a column group (/coverage/lat_deg).
struct ColumnScale {
  std::string name;            // e.g. "weight_component"
  std::vector<double> values;  // its width values
  std::string unit;            // "" for none
  std::vector<std::string> names;  // optional attribute "names"
  std::vector<std::pair<std::string, std::vector<double>>> double_attrs;  // e.g. bin_edges_km
  std::string group = "";      // "" for the root, else the group holding it
};

struct ResultColumn {
  std::string name;  // dataset /<group>/<name>
  std::string group = "results";  // another group (e.g. "coverage") for analysis arrays
  ColumnType type = ColumnType::kFloat64;
  std::string units;  // "units" attribute
  std::string description;
  std::size_t width = 1;  // values per sample; > 1 makes a [n, width] dataset
  std::string scale;      // ColumnScale of the second dimension when width > 1
  // More than one trailing dimension ([n, lat, lon]): their lengths (width is the product)
  // and ColumnScale names, outermost first; empty for [n] and [n, width] columns.
  std::vector<std::size_t> shape = {};
  std::vector<std::string> scales = {};
  double blank = std::numeric_limits<double>::quiet_NaN();  // value of an unwritten row
  bool summary = false;   // one of the columns `perilune summary` prints
  std::vector<std::pair<std::string, std::vector<double>>> double_attrs;
};

// A column declaration in one call (kinds' tables). Out of line: GCC 12 reports a false
// -Wrestrict on the string copies when it is inlined into a long table (GCC PR 105329).
ResultColumn make_column(const char* name, ColumnType type, const char* units, const char* description,
                         double blank = std::numeric_limits<double>::quiet_NaN(), bool summary = false);

struct TrajectoryVariable {
  std::string name;  // dataset /trajectories/<name>
  std::string units;
  std::string description;
};

struct ResultSchema {
  std::vector<ColumnScale> scales;
  std::vector<ResultColumn> columns;
  std::vector<TrajectoryVariable> trajectory;  // every variable the kind can record
  // The values of /results/stop_event this kind writes, with what each means (docs).
  std::vector<std::pair<std::string, std::string>> stop_events;

  // Offset of a column's first value in SampleRow::values; throws std::out_of_range.
  std::size_t offset(const std::string& column) const;
  const ResultColumn& column(const std::string& name) const;
  bool has_column(const std::string& name) const;
  std::size_t row_width() const;
  // A row with every column at its blank value.
  std::vector<double> blank_values() const;
  const TrajectoryVariable* trajectory_variable(const std::string& name) const;
  // The groups holding columns ("results" and any other, e.g. "coverage").
  std::vector<std::string> column_groups() const;
};

}  // namespace perilune::io
