#include "io/result_schema.hpp"

#include <algorithm>
#include <stdexcept>

namespace perilune::io {

ResultColumn make_column(const char* name, ColumnType type, const char* units, const char* description, double blank,
                         bool summary) {
  ResultColumn c;
  c.name = name;
  c.type = type;
  c.units = units;
  c.description = description;
  c.blank = blank;
  c.summary = summary;
  return c;
}

std::size_t ResultSchema::offset(const std::string& name) const {
  std::size_t o = 0;
  for (const ResultColumn& c : columns) {
    if (c.name == name) return o;
    o += c.width;
  }
  throw std::out_of_range("result column '" + name + "' is not in this kind's table");
}

const ResultColumn& ResultSchema::column(const std::string& name) const {
  for (const ResultColumn& c : columns)
    if (c.name == name) return c;
  throw std::out_of_range("result column '" + name + "' is not in this kind's table");
}

bool ResultSchema::has_column(const std::string& name) const {
  for (const ResultColumn& c : columns)
    if (c.name == name) return true;
  return false;
}

std::size_t ResultSchema::row_width() const {
  std::size_t w = 0;
  for (const ResultColumn& c : columns) w += c.width;
  return w;
}

std::vector<double> ResultSchema::blank_values() const {
  std::vector<double> v;
  v.reserve(row_width());
  for (const ResultColumn& c : columns) v.insert(v.end(), c.width, c.blank);
  return v;
}

const TrajectoryVariable* ResultSchema::trajectory_variable(const std::string& name) const {
  for (const TrajectoryVariable& t : trajectory)
    if (t.name == name) return &t;
  return nullptr;
}

std::vector<std::string> ResultSchema::column_groups() const {
  std::vector<std::string> out = {"results"};
  for (const ResultColumn& c : columns)
    if (std::find(out.begin(), out.end(), c.group) == out.end()) out.push_back(c.group);
  return out;
}

}  // namespace perilune::io
