// ResultsReader and read_results: a results file read back in blocks of rows, its fixed groups and Sobol' indices.
#include "io/results_file_internal.hpp"

namespace perilune::io {
using namespace detail;

RootAttributes read_root_attributes(const std::filesystem::path& path) {
  const H5Handle f = open_for_reading(path);
  return root_attributes(f, path);
}

namespace {
std::vector<FixedDataset> fixed_datasets(hid_t f, const ResultSchema& schema);  // below, beside read_results
}  // namespace

struct ResultsReader::Impl {
  H5Handle file;
  std::filesystem::path path;
  RootAttributes attrs;
  const ResultSchema* schema = nullptr;
  std::size_t n = 0;
};

ResultsReader::ResultsReader(const std::filesystem::path& path, const ResultSchema& schema) : impl_(std::make_unique<Impl>()) {
  impl_->file = open_for_reading(path);
  impl_->path = path;
  impl_->attrs = root_attributes(impl_->file, path);
  impl_->schema = &schema;
  impl_->n = static_cast<std::size_t>(std::stod(impl_->attrs.get("n_samples")));
}

ResultsReader::~ResultsReader() = default;
const RootAttributes& ResultsReader::attrs() const { return impl_->attrs; }
std::size_t ResultsReader::n_samples() const { return impl_->n; }

std::vector<std::string> ResultsReader::input_names() const {
  if (!exists(impl_->file, "inputs")) return {};
  H5Handle gin = checked_handle(H5Gopen2(impl_->file, "inputs", H5P_DEFAULT), H5Gclose, "open /inputs");
  std::vector<std::string> out;
  for (const std::string& name : link_names(gin, H5_INDEX_NAME))
    if (name != "grid_index") out.push_back(name);
  return out;
}

std::vector<double> ResultsReader::input(const std::string& name, std::size_t begin, std::size_t end) const {
  std::vector<double> out(end - begin);
  H5Handle d = checked_handle(H5Dopen2(impl_->file, ("inputs/" + name).c_str(), H5P_DEFAULT), H5Dclose, "open input " + name);
  read_rows_of(d, H5T_NATIVE_DOUBLE, begin, end, out.data());
  return out;
}

std::vector<std::int8_t> ResultsReader::statuses(std::size_t begin, std::size_t end) const {
  std::vector<std::int8_t> out(end - begin);
  H5Handle d = checked_handle(H5Dopen2(impl_->file, "results/status", H5P_DEFAULT), H5Dclose, "open results/status");
  read_rows_of(d, H5T_NATIVE_INT8, begin, end, out.data());
  return out;
}

std::vector<double> ResultsReader::column(const std::string& name, std::size_t begin, std::size_t end) const {
  const ResultColumn& col = impl_->schema->column(name);
  const std::string path = col.group + "/" + name;
  if (!exists(impl_->file, path)) return std::vector<double>((end - begin) * col.width, col.blank);
  std::vector<double> out((end - begin) * col.width);
  H5Handle d = checked_handle(H5Dopen2(impl_->file, path.c_str(), H5P_DEFAULT), H5Dclose, "open " + path);
  const std::vector<hsize_t> dims = dims_of(d);
  std::size_t w = 1;
  for (std::size_t k = 1; k < dims.size(); ++k) w *= static_cast<std::size_t>(dims[k]);
  if (w != col.width)
    throw std::runtime_error(impl_->path.string() + ": " + path + " has " + std::to_string(w) +
                             " values per sample; the campaign's layout has " + std::to_string(col.width));
  if (dims.empty() || dims[0] < end) throw std::runtime_error(impl_->path.string() + ": " + path + " is shorter than n_samples");
  read_rows_of(d, H5T_NATIVE_DOUBLE, begin, end, out.data());
  return out;
}

std::vector<double> ResultsReader::values(std::size_t begin, std::size_t end) const {
  const ResultSchema& S = *impl_->schema;
  return interleave_columns(S, end - begin, [&](std::size_t c, std::vector<double>& col) { col = column(S.columns[c].name, begin, end); });
}

std::vector<double> ResultsReader::wall_seconds(std::size_t begin, std::size_t end) const {
  std::vector<double> out(end - begin, std::numeric_limits<double>::quiet_NaN());
  if (!exists(impl_->file, "results/wall_seconds")) return out;
  H5Handle d = checked_handle(H5Dopen2(impl_->file, "results/wall_seconds", H5P_DEFAULT), H5Dclose, "open results/wall_seconds");
  read_rows_of(d, H5T_NATIVE_DOUBLE, begin, end, out.data());
  return out;
}

// Fixed-length strings of rows [begin, end) of dataset `name` ("" for each when it is absent:
// files of older formats).
std::vector<std::string> ResultsReader::strings(const std::string& name, std::size_t length, std::size_t begin,
                                                std::size_t end) const {
  std::vector<std::string> out(end - begin);
  if (!exists(impl_->file, name)) return out;
  H5Handle t = fixed_string_type(length);
  std::vector<char> buf((end - begin) * length);
  H5Handle d = checked_handle(H5Dopen2(impl_->file, name.c_str(), H5P_DEFAULT), H5Dclose, "open " + name);
  read_rows_of(d, t, begin, end, buf.data());
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = std::string(buf.data() + k * length, strnlen(buf.data() + k * length, length));
  return out;
}

std::vector<std::string> ResultsReader::messages(std::size_t begin, std::size_t end) const {
  return strings("results/message", kMessageLength, begin, end);
}

std::vector<FixedDataset> ResultsReader::fixed() const { return fixed_datasets(impl_->file, *impl_->schema); }

std::vector<SampleRow> ResultsReader::rows(std::size_t begin, std::size_t end, bool trajectories) const {
  const std::size_t n = end - begin, width = impl_->schema->row_width();
  const std::vector<std::int8_t> st = statuses(begin, end);
  const std::vector<double> v = values(begin, end), wall = wall_seconds(begin, end);
  const std::vector<std::string> msg = messages(begin, end);
  const std::vector<std::string> events = strings("results/stop_event", kStopEventLength, begin, end);
  std::vector<std::vector<float>> traj;  // per variable, [row][n_out]
  std::size_t n_out = 0;
  if (trajectories && exists(impl_->file, "trajectories")) {
    H5Handle gtr = checked_handle(H5Gopen2(impl_->file, "trajectories", H5P_DEFAULT), H5Gclose, "open /trajectories");
    for (const std::string& name : link_names(gtr, H5_INDEX_CRT_ORDER)) {
      H5Handle d = checked_handle(H5Dopen2(gtr, name.c_str(), H5P_DEFAULT), H5Dclose, "open trajectory " + name);
      if (name == "time_days") {
        n_out = dims_of(d).at(0);
        continue;
      }
      const std::vector<hsize_t> dims = dims_of(d);
      std::vector<float> block(n * (dims.size() > 1 ? dims[1] : 0));
      read_rows_of(d, H5T_NATIVE_FLOAT, begin, end, block.data());
      traj.push_back(std::move(block));
    }
  }
  std::vector<SampleRow> out(n);
  for (std::size_t k = 0; k < n; ++k) {
    SampleRow& r = out[k];
    r.index = begin + k;
    r.status = static_cast<SampleStatus>(st[k]);
    r.message = msg[k];
    r.stop_event = events[k];
    r.wall_seconds = wall[k];
    r.values.assign(v.begin() + static_cast<long>(k * width), v.begin() + static_cast<long>((k + 1) * width));
    if (r.status != SampleStatus::kPending)
      for (const std::vector<float>& t : traj) {
        const std::size_t w = n ? t.size() / n : 0;
        r.trajectory.emplace_back(t.begin() + static_cast<long>(k * w), t.begin() + static_cast<long>(k * w + std::min(w, n_out)));
      }
  }
  return out;
}

AnalysisGroupContents read_analysis_group(const std::filesystem::path& path, const std::string& group, const std::string& label_scale) {
  const H5Handle f = open_for_reading(path);
  AnalysisGroupContents out;
  if (!exists(f, group)) return out;
  H5Handle g = checked_handle(H5Gopen2(f, group.c_str(), H5P_DEFAULT), H5Gclose, "open /" + group);
  for (const std::string& sub : link_names(g, H5_INDEX_NAME)) {
    H5Handle gc(H5Gopen2(g, sub.c_str(), H5P_DEFAULT), H5Gclose);
    if (!gc.valid()) continue;  // a dataset of the group itself
    const std::string at = "/" + group + "/" + sub + "/";
    out.subgroups.push_back(sub);
    if (out.labels.empty()) {
      H5Handle d = checked_handle(H5Dopen2(gc, label_scale.c_str(), H5P_DEFAULT), H5Dclose, "open " + at + label_scale);
      const std::size_t n = static_cast<std::size_t>(dims_of(d).at(0));
      H5Handle t = variable_string_type();
      std::vector<char*> ptrs(n, nullptr);
      check(H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()), "read " + at + label_scale);
      for (char* p : ptrs) out.labels.emplace_back(p ? p : "");
      H5Handle sp = checked_handle(H5Dget_space(d), H5Sclose, "dataspace");
      H5Dvlen_reclaim(t, sp, H5P_DEFAULT, ptrs.data());
    }
    for (const std::string& name : link_names(gc, H5_INDEX_NAME)) {
      H5Handle d = checked_handle(H5Dopen2(gc, name.c_str(), H5P_DEFAULT), H5Dclose, "open " + at + name);
      H5Handle type(H5Dget_type(d), H5Tclose);
      if (H5Tget_class(type) != H5T_FLOAT || H5DSis_scale(d) > 0) continue;  // the scales
      std::size_t count = 1;
      for (hsize_t x : dims_of(d)) count *= static_cast<std::size_t>(x);
      out.values[sub + "/" + name] = read_all<double>(gc, name, H5T_NATIVE_DOUBLE, count);
    }
  }
  return out;
}

namespace {

// Groups outside the standard layout: fixed datasets (e.g. /tuning), carried by a merge.
std::vector<FixedDataset> fixed_datasets(hid_t f, const ResultSchema& schema) {
  std::vector<FixedDataset> out;
  const std::vector<std::string> column_groups = schema.column_groups();
  H5Handle root = checked_handle(H5Gopen2(f, "/", H5P_DEFAULT), H5Gclose, "open /");
  for (const std::string& g : link_names(root, H5_INDEX_NAME)) {
    if (kStandardGroups.count(g)) continue;
    if (std::find(column_groups.begin(), column_groups.end(), g) != column_groups.end()) continue;  // the kind's columns
    H5Handle grp(H5Gopen2(f, g.c_str(), H5P_DEFAULT), H5Gclose);
    if (!grp.valid()) continue;  // a root dataset (a dimension scale), not a group
    if (H5Aexists(grp, kTableAttribute) > 0) continue;  // an analysis table written after the run
    for (const std::string& name : link_names(grp, H5_INDEX_NAME)) {
      H5Handle d(H5Dopen2(grp, name.c_str(), H5P_DEFAULT), H5Dclose);
      if (!d.valid()) continue;
      H5Handle type(H5Dget_type(d), H5Tclose);
      if (H5Tget_class(type) != H5T_FLOAT && H5Tget_class(type) != H5T_INTEGER) continue;
      if (H5DSis_scale(d) > 0) continue;  // an index scale, remade when the dataset is written
      FixedDataset fx;
      fx.group = g;
      fx.name = name;
      fx.unit = read_string_attr(d, "units");
      fx.description = read_string_attr(d, "description");
      std::size_t count = 1;
      for (hsize_t x : dims_of(d)) {
        fx.dim_names.push_back(attached_scale_name(d, static_cast<unsigned>(fx.dims.size())));
        fx.dims.push_back(static_cast<std::size_t>(x));
        count *= static_cast<std::size_t>(x);
      }
      fx.values = read_all<double>(grp, name, H5T_NATIVE_DOUBLE, count);
      out.push_back(std::move(fx));
    }
  }
  return out;
}

}  // namespace

ResultsContents read_results(const std::filesystem::path& path, const ResultSchema& schema, bool trajectories) {
  const H5Handle f = open_for_reading(path);
  ResultsContents c;
  c.attrs = root_attributes(f, path);
  const std::size_t n = static_cast<std::size_t>(std::stod(c.attrs.get("n_samples")));
  c.n_samples = n;

  if (exists(f, "inputs")) {
    H5Handle gin = checked_handle(H5Gopen2(f, "inputs", H5P_DEFAULT), H5Gclose, "open /inputs");
    for (const std::string& name : link_names(gin, H5_INDEX_NAME)) {
      if (name == "grid_index") continue;
      InputColumn col;
      col.name = name;
      col.values = read_all<double>(f, "inputs/" + name, H5T_NATIVE_DOUBLE, n);
      H5Handle d = checked_handle(H5Dopen2(gin, name.c_str(), H5P_DEFAULT), H5Dclose, "open input " + name);
      col.unit = read_string_attr(d, "units");
      c.inputs.push_back(std::move(col));
    }
  }

  c.rows = ResultsReader(path, schema).rows(0, n, trajectories);
  c.fixed = fixed_datasets(f, schema);
  return c;
}

}  // namespace perilune::io
