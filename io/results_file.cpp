#include "io/results_file.hpp"

#include <hdf5.h>
#include <hdf5_hl.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <stdexcept>
#include <tuple>
#include <type_traits>
#include <utility>

#include "io/h5_handle.hpp"

namespace perilune::io {
namespace {

constexpr std::size_t kMessageLength = 256;
constexpr std::size_t kStopEventLength = 32;
constexpr const char* kTableAttribute = "perilune_table";  // marks a group written by write_table
// Groups and root datasets of the standard layout; any other group (e.g. /tuning) holds
// fixed datasets that a merge carries over.
const std::set<std::string> kStandardGroups = {"inputs", "results", "trajectories", "statistics", "sensitivity"};

void check(herr_t st, const std::string& what) {
  if (st < 0) {
    note_hdf5_failure();
    throw std::runtime_error("HDF5: " + what + " failed");
  }
}

H5Handle variable_string_type() {
  H5Handle t = checked_handle(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  return t;
}

H5Handle fixed_string_type(std::size_t length) {
  H5Handle t = checked_handle(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
  H5Tset_size(t, length);
  H5Tset_strpad(t, H5T_STR_NULLTERM);
  return t;
}

void attr_string(hid_t obj, const std::string& name, const std::string& value) {
  H5Handle t = variable_string_type();
  H5Handle sp = checked_handle(H5Screate(H5S_SCALAR), H5Sclose, "dataspace");
  H5Handle a = checked_handle(H5Acreate2(obj, name.c_str(), t, sp, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, "attribute " + name);
  const char* p = value.c_str();
  check(H5Awrite(a, t, &p), "write attribute " + name);
}

void attr_double(hid_t obj, const std::string& name, double v) {
  H5Handle sp = checked_handle(H5Screate(H5S_SCALAR), H5Sclose, "dataspace");
  H5Handle a = checked_handle(H5Acreate2(obj, name.c_str(), H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, name);
  check(H5Awrite(a, H5T_NATIVE_DOUBLE, &v), "write attribute " + name);
}

void attr_doubles(hid_t obj, const std::string& name, const std::vector<double>& v) {
  const hsize_t n = v.size();
  H5Handle sp = checked_handle(H5Screate_simple(1, &n, nullptr), H5Sclose, "dataspace");
  H5Handle a = checked_handle(H5Acreate2(obj, name.c_str(), H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, name);
  check(H5Awrite(a, H5T_NATIVE_DOUBLE, v.data()), "write attribute " + name);
}

void attr_strings(hid_t obj, const std::string& name, const std::vector<std::string>& v) {
  H5Handle t = variable_string_type();
  const hsize_t n = v.size();
  H5Handle sp = checked_handle(n ? H5Screate_simple(1, &n, nullptr) : H5Screate(H5S_NULL), H5Sclose, "dataspace");
  H5Handle a = checked_handle(H5Acreate2(obj, name.c_str(), t, sp, H5P_DEFAULT, H5P_DEFAULT), H5Aclose, name);
  std::vector<const char*> ptrs;
  for (const auto& s : v) ptrs.push_back(s.c_str());
  if (n) check(H5Awrite(a, t, ptrs.data()), "write attribute " + name);
}

// Chunked dataset with a fill value; compressed when it is large.
H5Handle make_dataset(hid_t group, const std::string& name, hid_t type, std::vector<hsize_t> dims,
                      std::vector<hsize_t> chunk, const void* fill, bool compress, const std::string& unit) {
  std::vector<hsize_t> maxdims = dims;
  H5Handle sp = checked_handle(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), maxdims.data()), H5Sclose, "dataspace");
  H5Handle dcpl = checked_handle(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "property list");
  for (std::size_t k = 0; k < chunk.size(); ++k) chunk[k] = std::max<hsize_t>(1, std::min(chunk[k], std::max<hsize_t>(dims[k], 1)));
  bool any_zero = false;
  for (auto d : dims) any_zero |= d == 0;
  if (!any_zero) {
    H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data());
    if (compress) {
      H5Pset_shuffle(dcpl);
      H5Pset_deflate(dcpl, 4);
    }
  }
  if (fill) H5Pset_fill_value(dcpl, type, fill);
  H5Pset_fill_time(dcpl, H5D_FILL_TIME_ALLOC);
  H5Handle ds = checked_handle(H5Dcreate2(group, name.c_str(), type, sp, H5P_DEFAULT, dcpl, H5P_DEFAULT), H5Dclose, "create dataset " + name);
  if (!unit.empty()) attr_string(ds, "units", unit);
  return ds;
}

void write_all(hid_t ds, hid_t memtype, const void* data) {
  check(H5Dwrite(ds, memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write");
}

// The contract's four values; "skipped" (4) only in files of refined grids, so every other
// file keeps exactly the enum of ../shared/spec/interface.md.
H5Handle status_enum_type(bool with_skipped) {
  H5Handle t = checked_handle(H5Tenum_create(H5T_NATIVE_INT8), H5Tclose, "enum type");
  const char* names[] = {"pending", "impact", "max_duration", "failed", "skipped"};
  for (std::int8_t v = 0; v < (with_skipped ? 5 : 4); ++v) H5Tenum_insert(t, names[v], &v);
  return t;
}

hid_t native_type(ColumnType t) {
  switch (t) {
    case ColumnType::kInt32: return H5T_NATIVE_INT32;
    case ColumnType::kInt64: return H5T_NATIVE_INT64;
    case ColumnType::kFloat64: break;
  }
  return H5T_NATIVE_DOUBLE;
}

H5Handle make_scale(hid_t group, const std::string& name, const std::vector<double>& values, const std::string& unit) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  H5Handle ds = make_dataset(group, name, H5T_NATIVE_DOUBLE, {values.size()}, {values.size()}, &nan, false, unit);
  if (!values.empty()) write_all(ds, H5T_NATIVE_DOUBLE, values.data());
  check(H5DSset_scale(ds, name.c_str()), "set dimension scale");
  return ds;
}

// Opens a results file for reading, as a SWMR reader when it is being (or was last) written
// in SWMR mode, so a file left by a killed writer is readable.
H5Handle open_for_reading(const std::filesystem::path& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, H5P_DEFAULT);
  if (f < 0) f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw std::runtime_error(path.string() + ": not a readable HDF5 results file");
  return H5Handle(f, H5Fclose);
}

bool exists(hid_t loc, const std::string& name) {
  // H5Lexists on "a/b" fails (rather than answering no) when "a" is missing: check each part.
  std::size_t from = 0;
  while (true) {
    const std::size_t slash = name.find('/', from);
    const std::string part = name.substr(0, slash);
    if (H5Lexists(loc, part.c_str(), H5P_DEFAULT) <= 0) return false;
    if (slash == std::string::npos) return true;
    from = slash + 1;
  }
}

// Index dimension scales for groups outside the standard layout (analysis tables, /tuning):
// netCDF readers (xarray through h5netcdf) need every axis of every dataset named. Dimension
// k of a dataset is `names[k]` when given, else "row" for the leading axis and
// "<dataset>_dim<k>" for the others; a scale of that name already in the group with another
// length is not reused (the dataset's own "<dataset>_dim<k>" is made instead). The scales
// hold 0, 1, ..., length - 1.
void attach_index_scales(hid_t group, hid_t dataset, const std::string& dataset_name, const std::vector<hsize_t>& dims,
                         const std::vector<std::string>& names = {}) {
  for (std::size_t k = 0; k < dims.size(); ++k) {
    std::string name = k < names.size() && !names[k].empty() ? names[k]
                       : k == 0                              ? std::string("row")
                                                             : dataset_name + "_dim" + std::to_string(k);
    auto length_of = [&](const std::string& n) -> long long {
      if (!exists(group, n)) return -1;
      H5Handle d = checked_handle(H5Dopen2(group, n.c_str(), H5P_DEFAULT), H5Dclose, "open scale " + n);
      H5Handle sp = checked_handle(H5Dget_space(d), H5Sclose, "dataspace");
      hsize_t len = 0;
      return H5Sget_simple_extent_ndims(sp) == 1 && H5DSis_scale(d) > 0 && H5Sget_simple_extent_dims(sp, &len, nullptr) == 1
                 ? static_cast<long long>(len)
                 : -2;
    };
    long long have = length_of(name);
    if (have != -1 && have != static_cast<long long>(dims[k])) {
      name = dataset_name + "_dim" + std::to_string(k);
      have = length_of(name);
    }
    if (have == -1) {
      std::vector<double> index(dims[k]);
      for (std::size_t i = 0; i < index.size(); ++i) index[i] = static_cast<double>(i);
      make_scale(group, name, index, "1");
    }
    H5Handle scale = checked_handle(H5Dopen2(group, name.c_str(), H5P_DEFAULT), H5Dclose, "open scale " + name);
    check(H5DSattach_scale(dataset, scale, static_cast<unsigned>(k)), "attach scale " + name + " to " + dataset_name);
  }
}

// The name of the dimension scale attached to axis `k` of `dataset` ("" if none).
std::string attached_scale_name(hid_t dataset, unsigned k) {
  std::string name;
  auto visit = [](hid_t, unsigned, hid_t scale, void* out) -> herr_t {
    const ssize_t len = H5DSget_scale_name(scale, nullptr, 0);
    if (len > 0) {
      std::string s(static_cast<std::size_t>(len) + 1, '\0');
      H5DSget_scale_name(scale, s.data(), s.size());
      s.resize(static_cast<std::size_t>(len));
      *static_cast<std::string*>(out) = s;
    }
    return 1;  // the first scale is the one
  };
  if (H5DSget_num_scales(dataset, k) > 0) H5DSiterate_scales(dataset, k, nullptr, visit, &name);
  return name;
}

// Every element of dataset `name` as `T` (converted by HDF5 from the stored type).
template <class T>
std::vector<T> read_all(hid_t f, const std::string& name, hid_t memtype, std::size_t count) {
  std::vector<T> v(count);
  H5Handle d = checked_handle(H5Dopen2(f, name.c_str(), H5P_DEFAULT), H5Dclose, "open " + name);
  if (count) check(H5Dread(d, memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), "read " + name);
  return v;
}

std::vector<hsize_t> dims_of(hid_t d) {
  H5Handle sp = checked_handle(H5Dget_space(d), H5Sclose, "dataspace");
  const int rank = H5Sget_simple_extent_ndims(sp);
  std::vector<hsize_t> dims(static_cast<std::size_t>(std::max(rank, 0)));
  if (rank > 0) H5Sget_simple_extent_dims(sp, dims.data(), nullptr);
  return dims;
}

std::string read_string_attr(hid_t obj, const char* name) {
  if (H5Aexists(obj, name) <= 0) return "";
  H5Handle a = checked_handle(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose, std::string("attribute ") + name);
  H5Handle t = checked_handle(H5Aget_type(a), H5Tclose, "attribute type");
  if (H5Tget_class(t) != H5T_STRING || H5Tis_variable_str(t) <= 0) return "";
  H5Handle mt = checked_handle(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
  H5Tset_size(mt, H5T_VARIABLE);
  H5Tset_cset(mt, H5Tget_cset(t));
  char* p = nullptr;
  std::string out;
  if (H5Aread(a, mt, &p) >= 0 && p) {
    out = p;
    H5free_memory(p);
  }
  return out;
}

struct AttrVisit {
  RootAttributes* out;
};

herr_t visit_root_attr(hid_t loc, const char* name, const H5A_info_t*, void* data) {
  RootAttributes& r = *static_cast<AttrVisit*>(data)->out;
  H5Handle a(H5Aopen(loc, name, H5P_DEFAULT), H5Aclose);
  if (!a.valid()) return 0;
  H5Handle t(H5Aget_type(a), H5Tclose);
  H5Handle sp(H5Aget_space(a), H5Sclose);
  if (H5Sget_simple_extent_npoints(sp) != 1) return 0;
  const H5T_class_t cls = H5Tget_class(t);
  if (cls == H5T_STRING) {
    const std::string s = read_string_attr(loc, name);
    r.strings[name] = s;
    r.text[name] = s;
  } else if (cls == H5T_FLOAT || cls == H5T_INTEGER) {
    double v = 0;
    H5Aread(a, H5T_NATIVE_DOUBLE, &v);
    r.numbers[name] = v;
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    r.text[name] = buf;
  }
  return 0;
}

RootAttributes root_attributes(hid_t f, const std::filesystem::path& path) {
  RootAttributes r;
  AttrVisit v{&r};
  hsize_t idx = 0;
  H5Aiterate2(f, H5_INDEX_NAME, H5_ITER_INC, &idx, visit_root_attr, &v);
  if (r.get("format") != "perilune-campaign")
    throw std::runtime_error(path.string() + ": not a Perilune results file (root attribute format != perilune-campaign)");
  const std::string n = r.get("n_samples");
  char* end = nullptr;
  const double ns = n.empty() ? -1.0 : std::strtod(n.c_str(), &end);
  if (!(ns >= 0) || (end && *end))
    throw std::runtime_error(path.string() + ": root attribute n_samples is missing or not a count");
  return r;
}

std::vector<std::string> link_names(hid_t group, H5_index_t order) {
  H5G_info_t info;
  check(H5Gget_info(group, &info), "group info");
  std::vector<std::string> names;
  for (hsize_t k = 0; k < info.nlinks; ++k) {
    const ssize_t len = H5Lget_name_by_idx(group, ".", order, H5_ITER_INC, k, nullptr, 0, H5P_DEFAULT);
    std::string s(static_cast<std::size_t>(std::max<ssize_t>(len, 0)), '\0');
    H5Lget_name_by_idx(group, ".", order, H5_ITER_INC, k, s.data(), s.size() + 1, H5P_DEFAULT);
    names.push_back(s);
  }
  return names;
}

// /sensitivity: the per-sample design datasets (written now) and every index dataset (NaN
// until write_statistics), keyed "sensitivity/<column>/<dataset>". Each column's group holds
// its own copies of the scales (the input names and the grid axes), so
// xarray.open_dataset(group="sensitivity/<column>") shows them as coordinates.
H5Handle string_scale(hid_t group, const std::string& name, const std::vector<std::string>& values) {
  const hsize_t n = values.size();
  H5Handle st = variable_string_type();
  H5Handle sp = checked_handle(H5Screate_simple(1, &n, nullptr), H5Sclose, "dataspace");
  H5Handle d = checked_handle(H5Dcreate2(group, name.c_str(), st, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose, "dataset " + name);
  std::vector<const char*> ptrs;
  for (const std::string& x : values) ptrs.push_back(x.c_str());
  if (n) write_all(d, st, ptrs.data());
  check(H5DSset_scale(d, name.c_str()), "set dimension scale");
  return d;
}

std::map<std::string, H5Handle> create_sensitivity(hid_t file, const SensitivityLayout& S, std::size_t n, hid_t sample,
                                                   const std::vector<StatScale>& stat_scales) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  H5Handle g = checked_handle(H5Gcreate2(file, "sensitivity", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "group sensitivity");
  for (const auto& [k, v] : S.string_attrs) attr_string(g, k, v);
  for (const auto& [k, v] : S.number_attrs) attr_double(g, k, v);

  const std::int32_t zero = 0;
  const hsize_t chunk = std::min<std::size_t>(std::max<std::size_t>(n, 1), 65536);
  for (const auto& [name, values, what] :
       {std::tuple{"saltelli_matrix", &S.matrix, "Saltelli design matrix of the sample: 0 = A, 1 = B, 2 + i = A_B^(i) (input i from B)"},
        std::tuple{"saltelli_row", &S.row, "row of the sample within its design matrix"}}) {
    H5Handle d = make_dataset(g, name, H5T_NATIVE_INT32, {n}, {chunk}, &zero, n > 4096, "1");
    if (n) write_all(d, H5T_NATIVE_INT32, values->data());
    attr_string(d, "description", what);
    H5DSattach_scale(d, sample, 0);
  }

  std::map<std::string, H5Handle> out;
  const hsize_t ni = S.inputs.size();
  for (std::size_t c = 0; c < S.columns.size(); ++c) {
    const std::string& col = S.columns[c];
    H5Handle gc = checked_handle(H5Gcreate2(g, col.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "group sensitivity/" + col);
    H5Handle input = string_scale(gc, "input", S.inputs);
    attr_string(input, "description", "the dispersed inputs, in the order of [dispersion]");
    std::vector<H5Handle> grid;
    std::vector<hsize_t> shape;
    for (const std::string& dim : S.grid_dims)
      for (const StatScale& sc : stat_scales)
        if (sc.name == dim) {
          grid.push_back(make_scale(gc, sc.name, sc.values, sc.unit));
          shape.push_back(sc.values.size());
        }
    auto add = [&](const std::string& ds, bool per_input, const std::string& unit) {
      std::vector<hsize_t> sh = shape;
      if (per_input) sh.push_back(ni);
      if (sh.empty()) sh.push_back(1);  // a campaign without a grid: one value
      H5Handle d = make_dataset(gc, ds, H5T_NATIVE_DOUBLE, sh, sh, &nan, false, unit);
      for (std::size_t a = 0; a < grid.size(); ++a) H5DSattach_scale(d, grid[a], static_cast<unsigned>(a));
      if (per_input) H5DSattach_scale(d, input, static_cast<unsigned>(grid.size()));
      out.emplace("sensitivity/" + col + "/" + ds, std::move(d));
    };
    for (const std::string& ds : S.datasets) add(ds, true, "1");
    for (const auto& [ds, own_unit] : S.grid_datasets) add(ds, false, own_unit ? S.column_units[c] : "1");
  }
  return out;
}


// Rows buffered between checkpoints, column by column, so that a checkpoint stores each
// dataset with one HDF5 call (a selection of every run of consecutive indices) rather than one
// call per dataset per row: the writer's cost per row drops from ~100 us to a few.
struct PendingRows {
  std::vector<std::size_t> index;
  std::vector<std::int8_t> status;
  std::vector<double> wall;
  std::vector<std::vector<double>> columns;  // per schema column, [row][width]
  std::vector<char> message, event;          // fixed-length strings, [row][length]
  std::vector<std::vector<float>> traj;      // per trajectory variable, [row][n_out]
  std::size_t size() const { return index.size(); }
  void clear() {
    index.clear();
    status.clear();
    wall.clear();
    for (auto& c : columns) c.clear();
    message.clear();
    event.clear();
    for (auto& t : traj) t.clear();
  }
};

// Rows [start, start + count) of the file, ascending and disjoint.
using RowRuns = std::vector<std::pair<hsize_t, hsize_t>>;

// Writes `data` - the rows of `runs` in order, all trailing elements of each - into dataset
// ds with one call: a union of hyperslabs for a few runs, a point selection for many (rows
// arriving scattered, e.g. a shard's every other sample: HDF5's hyperslab union grows
// quadratically with the blocks); [n, width] datasets with many runs write run by run.
void write_runs(hid_t ds, hid_t memtype, const RowRuns& runs, std::size_t rows, const void* data) {
  if (runs.empty()) return;
  constexpr std::size_t kUnionRuns = 32;
  H5Handle fs = checked_handle(H5Dget_space(ds), H5Sclose, "dataspace");
  const int rank = H5Sget_simple_extent_ndims(fs);
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank)), start(static_cast<std::size_t>(rank), 0);
  H5Sget_simple_extent_dims(fs, dims.data(), nullptr);
  hsize_t per_row = 1;
  for (int k = 1; k < rank; ++k) per_row *= dims[static_cast<std::size_t>(k)];
  if (per_row == 0) return;
  std::vector<hsize_t> count = dims;
  if (runs.size() > kUnionRuns && rank > 1) {
    const std::size_t size = H5Tget_size(memtype);
    const char* p = static_cast<const char*>(data);
    for (const auto& [first, n] : runs) {
      start[0] = first;
      count[0] = n;
      check(H5Sselect_hyperslab(fs, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr), "select rows");
      const hsize_t m = n * per_row;
      H5Handle ms = checked_handle(H5Screate_simple(1, &m, nullptr), H5Sclose, "dataspace");
      check(H5Dwrite(ds, memtype, ms, fs, H5P_DEFAULT, p), "write rows");
      p += m * size;
    }
    return;
  }
  if (runs.size() > kUnionRuns) {
    std::vector<hsize_t> points;
    points.reserve(rows);
    for (const auto& [first, n] : runs)
      for (hsize_t k = 0; k < n; ++k) points.push_back(first + k);
    check(H5Sselect_elements(fs, H5S_SELECT_SET, points.size(), points.data()), "select rows");
  } else {
    check(H5Sselect_none(fs), "select");
    for (const auto& [first, n] : runs) {
      start[0] = first;
      count[0] = n;
      check(H5Sselect_hyperslab(fs, H5S_SELECT_OR, start.data(), nullptr, count.data(), nullptr), "select rows");
    }
  }
  const hsize_t m = static_cast<hsize_t>(rows) * per_row;
  H5Handle ms = checked_handle(H5Screate_simple(1, &m, nullptr), H5Sclose, "dataspace");
  check(H5Dwrite(ds, memtype, ms, fs, H5P_DEFAULT, data), "write rows");
}

// Reads rows [begin, end) of dataset ds (all trailing elements) as memtype into out.
void read_rows_of(hid_t ds, hid_t memtype, std::size_t begin, std::size_t end, void* out) {
  if (end <= begin) return;
  H5Handle fs = checked_handle(H5Dget_space(ds), H5Sclose, "dataspace");
  const int rank = H5Sget_simple_extent_ndims(fs);
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank)), start(static_cast<std::size_t>(rank), 0);
  H5Sget_simple_extent_dims(fs, dims.data(), nullptr);
  std::vector<hsize_t> count = dims;
  start[0] = begin;
  count[0] = end - begin;
  hsize_t m = 1;
  for (hsize_t c : count) m *= c;
  if (m == 0) return;
  check(H5Sselect_hyperslab(fs, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr), "select rows");
  H5Handle ms = checked_handle(H5Screate_simple(1, &m, nullptr), H5Sclose, "dataspace");
  check(H5Dread(ds, memtype, ms, fs, H5P_DEFAULT, out), "read rows");
}

// The row-major value table [row][schema row width] of n rows, from each column's
// [row][width] values as `fetch(column index, values)` gives them.
template <class Fetch>
std::vector<double> interleave_columns(const ResultSchema& S, std::size_t n, Fetch&& fetch) {
  const std::size_t width = S.row_width();
  std::vector<double> out(n * width), col;
  std::size_t o = 0;
  for (std::size_t c = 0; c < S.columns.size(); ++c) {
    const std::size_t w = S.columns[c].width;
    fetch(c, col);
    for (std::size_t k = 0; k < n; ++k) std::copy_n(col.begin() + static_cast<long>(k * w), w, out.begin() + static_cast<long>(k * width + o));
    o += w;
  }
  return out;
}

}  // namespace

struct ResultsWriter::Impl {
  H5Handle file;
  ResultsLayout layout;
  H5Handle status_t, msg_t, event_t;
  H5Handle status_ds, message_ds, event_ds;
  std::vector<H5Handle> columns;  // in schema order
  std::vector<H5Handle> traj;
  std::map<std::string, H5Handle> stats;
  PendingRows pending;  // rows written since the last checkpoint, stored there as blocks
  std::filesystem::path path;
  bool closed = false;
  bool failed = false;  // a write failed: nothing more is written (close only releases)

  void create(const ResultsLayout& L, bool overwrite);

  // Runs one write step; an HDF5 failure becomes a WriteError naming the file and the OS
  // reason, and the writer stops writing (a second attempt could only tear the file further).
  template <class F>
  void guarded(const std::string& doing, F&& step) {
    if (failed) throw std::logic_error("results file " + path.string() + ": written after a write failure");
    try {
      step();
    } catch (const std::logic_error&) {
      throw;
    } catch (const WriteError&) {
      failed = true;
      throw;
    } catch (const std::runtime_error& e) {
      failed = true;
      throw WriteError(path, take_hdf5_os_error(), doing + ": " + e.what());
    }
  }
};

ResultsWriter::ResultsWriter(const std::filesystem::path& path, const ResultsLayout& L, bool overwrite)
    : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  impl_->guarded("create the file", [&] { impl_->create(L, overwrite); });
}

void ResultsWriter::Impl::create(const ResultsLayout& L, bool overwrite) {
  Impl& I = *this;

  I.layout = L;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  {
    H5Handle fapl = checked_handle(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "file access list");
    H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
    I.file = H5Handle(H5Fcreate(path.c_str(), overwrite ? H5F_ACC_TRUNC : H5F_ACC_EXCL, H5P_DEFAULT, fapl), H5Fclose);
  }
  if (!I.file.valid()) {
    note_hdf5_failure();
    throw std::runtime_error("cannot create results file " + path.string());
  }
  const std::size_t n = L.n_samples;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const ResultSchema& S = L.schema;

  for (const auto& [k, v] : L.string_attrs) attr_string(I.file, k, v);
  for (const auto& [k, v] : L.number_attrs) attr_double(I.file, k, v);

  std::vector<double> idx(n);
  for (std::size_t k = 0; k < n; ++k) idx[k] = static_cast<double>(k);
  H5Handle sample = make_scale(I.file, "sample", idx, "");
  // Groups of columns outside /results (e.g. /coverage) and of their scales.
  std::map<std::string, H5Handle> column_groups;
  auto group_of = [&](const std::string& g) -> hid_t {
    if (g.empty()) return I.file;
    auto it = column_groups.find(g);
    if (it == column_groups.end())
      it = column_groups.emplace(g, checked_handle(H5Gcreate2(I.file, g.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "group " + g)).first;
    return it->second;
  };
  std::map<std::string, H5Handle> col_scales;
  for (const ColumnScale& sc : S.scales) {
    H5Handle s = make_scale(group_of(sc.group), sc.name, sc.values, sc.unit);
    if (!sc.names.empty()) attr_strings(s, "names", sc.names);
    for (const auto& [an, av] : sc.double_attrs) attr_doubles(s, an, av);
    col_scales.emplace(sc.name, std::move(s));
  }

  // /inputs
  {
    H5Handle gin = checked_handle(H5Gcreate2(I.file, "inputs", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "group inputs");
    std::vector<H5Handle> cols;
    for (const InputColumn& col : L.inputs) {
      H5Handle dsx = make_dataset(gin, col.name, H5T_NATIVE_DOUBLE, {n}, {std::min<std::size_t>(n, 65536)}, &nan, n > 4096, col.unit);
      if (!col.values.empty()) write_all(dsx, H5T_NATIVE_DOUBLE, col.values.data());
      H5DSattach_scale(dsx, sample, 0);
      cols.push_back(std::move(dsx));
    }
    const std::size_t na = L.grid_axes.size(), width = std::max<std::size_t>(na, 1);
    const std::int32_t zero = 0;
    H5Handle g = make_dataset(gin, "grid_index", H5T_NATIVE_INT32, {n, width}, {std::min<std::size_t>(n, 65536), width}, &zero, false, "1");
    if (L.input_rows) {
      // Block by block, in the chunks' size: memory does not grow with the samples.
      constexpr std::size_t kBlock = 65536;
      std::vector<std::vector<double>> block;
      std::vector<std::int32_t> gi;
      for (std::size_t b = 0; b < n; b += kBlock) {
        const std::size_t e = std::min(n, b + kBlock);
        L.input_rows(b, e, block, gi);
        const RowRuns run = {{b, e - b}};
        for (std::size_t k = 0; k < L.inputs.size(); ++k)
          if (L.inputs[k].values.empty()) write_runs(cols[k], H5T_NATIVE_DOUBLE, run, e - b, block.at(k).data());
        if (L.grid_index.empty()) write_runs(g, H5T_NATIVE_INT32, run, e - b, gi.data());
      }
    }
    if (!L.grid_index.empty()) {
      std::vector<std::int32_t> gi(n * width, 0);
      for (std::size_t s = 0; s < n && na; ++s)
        for (std::size_t a = 0; a < na; ++a) gi[s * na + a] = L.grid_index[s][a];
      write_all(g, H5T_NATIVE_INT32, gi.data());
    }
    attr_strings(g, "axes", L.grid_axes);
    H5DSattach_scale(g, sample, 0);
    // The second axis named by the grid's keys, so netCDF readers see [sample, grid_axis].
    H5Handle axis = string_scale(I.file, "grid_axis", na ? L.grid_axes : std::vector<std::string>{"none"});
    H5DSattach_scale(g, axis, 1);
  }

  // /results: status, stop_event, message, wall_seconds, then the kind's columns.
  {
    const hid_t gres = group_of("results");
    const hsize_t rchunk = std::min<std::size_t>(std::max<std::size_t>(n, 1), 1024);
    I.status_t = status_enum_type(L.status_skipped);
    I.msg_t = fixed_string_type(kMessageLength);
    I.event_t = fixed_string_type(kStopEventLength);
    const std::int8_t status_pending = 0;
    I.status_ds = make_dataset(gres, "status", I.status_t, {n}, {rchunk}, &status_pending, false, "");
    attr_string(I.status_ds, "description", "pending 0, impact 1, max_duration 2, failed 3; a row is final once not pending");
    char empty[kMessageLength] = {};
    I.message_ds = make_dataset(gres, "message", I.msg_t, {n}, {rchunk}, empty, false, "");
    attr_string(I.message_ds, "description", "why a sample failed (empty otherwise)");
    I.event_ds = make_dataset(gres, "stop_event", I.event_t, {n}, {rchunk}, empty, false, "");
    std::string events;
    for (const auto& [e, what] : S.stop_events) events += (events.empty() ? "" : "; ") + e + ": " + what;
    attr_string(I.event_ds, "description", "the event that ended the sample (" + events + ")");
    std::vector<std::pair<std::string, hid_t>> attach;
    H5Handle wall = make_dataset(gres, "wall_seconds", H5T_NATIVE_DOUBLE, {n}, {rchunk}, &nan, false, "s");
    attr_string(wall, "description", "wall time of the sample's propagation");
    for (const ResultColumn& c : S.columns) {
      const hid_t type = native_type(c.type);
      const std::int64_t blank_i = static_cast<std::int64_t>(std::isnan(c.blank) ? 0.0 : c.blank);
      const std::int32_t blank_i32 = static_cast<std::int32_t>(blank_i);
      const void* fill = c.type == ColumnType::kFloat64 ? static_cast<const void*>(&c.blank)
                         : c.type == ColumnType::kInt32 ? static_cast<const void*>(&blank_i32)
                                                        : static_cast<const void*>(&blank_i);
      std::vector<hsize_t> dims = {n}, chunk = {rchunk};
      if (!c.shape.empty()) {
        // [n, a, b, ...]: chunks of whole rows, fewer rows when a row is large.
        hsize_t per_row = 1;
        for (std::size_t x : c.shape) per_row *= std::max<hsize_t>(x, 1);
        chunk[0] = std::max<hsize_t>(1, std::min<hsize_t>(rchunk, (1u << 17) / per_row));
        for (std::size_t x : c.shape) {
          dims.push_back(x);
          chunk.push_back(std::max<hsize_t>(x, 1));
        }
      } else if (c.width > 1) {
        dims.push_back(c.width);
        chunk.push_back(c.width);
      }
      H5Handle d = make_dataset(group_of(c.group), c.name, type, dims, chunk, fill, !c.shape.empty(), c.units);
      if (!c.description.empty()) attr_string(d, "description", c.description);
      for (const auto& [an, av] : c.double_attrs) attr_doubles(d, an, av);
      H5DSattach_scale(d, sample, 0);
      if (c.shape.empty() && c.width > 1 && !c.scale.empty()) H5DSattach_scale(d, col_scales.at(c.scale), 1);
      for (std::size_t a = 0; a < c.scales.size(); ++a) H5DSattach_scale(d, col_scales.at(c.scales[a]), static_cast<unsigned>(a + 1));
      I.columns.push_back(std::move(d));
    }
    for (hid_t d : {I.status_ds.id, I.message_ds.id, I.event_ds.id, wall.id}) H5DSattach_scale(d, sample, 0);
    I.columns.push_back(std::move(wall));  // last: written from SampleRow::wall_seconds
  }

  // /trajectories. Creation order is tracked so readers get the variables in the campaign's order.
  {
    H5Handle gcpl = checked_handle(H5Pcreate(H5P_GROUP_CREATE), H5Pclose, "group property list");
    H5Pset_link_creation_order(gcpl, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
    H5Handle gtr = checked_handle(H5Gcreate2(I.file, "trajectories", H5P_DEFAULT, gcpl, H5P_DEFAULT), H5Gclose, "group trajectories");
    H5Handle time = make_scale(gtr, "time_days", L.time_days, "day");
    const float fnan = std::numeric_limits<float>::quiet_NaN();
    for (const std::string& v : L.trajectory_vars) {
      const TrajectoryVariable* tv = S.trajectory_variable(v);
      H5Handle t = make_dataset(gtr, v, H5T_NATIVE_FLOAT, {n, L.time_days.size()}, {1, L.time_days.size()}, &fnan, true, tv ? tv->units : "1");
      if (tv && !tv->description.empty()) attr_string(t, "description", tv->description);
      H5DSattach_scale(t, sample, 0);
      if (!L.time_days.empty()) H5DSattach_scale(t, time, 1);
      I.traj.push_back(std::move(t));
    }
  }

  // /statistics: datasets over their scales, filled by write_statistics().
  {
    std::map<std::string, H5Handle> scales;
    std::map<std::string, std::size_t> sizes;
    H5Handle gst = checked_handle(H5Gcreate2(I.file, "statistics", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "group statistics");
    for (const StatScale& sc : L.stat_scales) {
      scales.emplace(sc.name, make_scale(gst, sc.name, sc.values, sc.unit));
      sizes[sc.name] = sc.values.size();
    }
    for (const StatSpec& sp : L.stat_specs) {
      std::vector<hsize_t> shape;
      for (const std::string& d : sp.dims) shape.push_back(sizes.at(d));
      H5Handle sd = make_dataset(gst, sp.name, H5T_NATIVE_DOUBLE, shape, shape, &nan, false, sp.unit);
      for (std::size_t a2 = 0; a2 < sp.dims.size(); ++a2) H5DSattach_scale(sd, scales.at(sp.dims[a2]), static_cast<unsigned>(a2));
      I.stats.emplace(sp.name, std::move(sd));
    }
  }

  if (L.has_sensitivity)
    for (auto& [name, d] : create_sensitivity(I.file, L.sensitivity, n, sample, L.stat_scales)) I.stats.emplace(name, std::move(d));

  std::map<std::string, H5Handle> fixed_groups;
  for (const FixedDataset& fx : L.fixed) {
    if (!fixed_groups.count(fx.group))
      fixed_groups.emplace(fx.group, checked_handle(H5Gcreate2(I.file, fx.group.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose, "group " + fx.group));
    std::vector<hsize_t> dims(fx.dims.begin(), fx.dims.end());
    H5Handle d = make_dataset(fixed_groups.at(fx.group), fx.name, H5T_NATIVE_DOUBLE, dims, dims, &nan, false, fx.unit);
    if (!fx.values.empty()) write_all(d, H5T_NATIVE_DOUBLE, fx.values.data());
    if (!fx.description.empty()) attr_string(d, "description", fx.description);
    attach_index_scales(fixed_groups.at(fx.group), d, fx.name, dims, fx.dim_names);
  }

  I.pending.columns.resize(S.columns.size());
  I.pending.traj.resize(I.traj.size());
  check(H5Fstart_swmr_write(I.file), "start SWMR write mode");
}

ResultsWriter::~ResultsWriter() {
  try {
    close();
  } catch (...) {
  }
}

void ResultsWriter::write(const SampleRow& r) {
  Impl& I = *impl_;
  const std::size_t k = r.index;
  const ResultSchema& S = I.layout.schema;
  if (I.failed) throw std::logic_error("results file " + I.path.string() + ": written after a write failure");
  if (r.values.size() != S.row_width())
    throw std::logic_error("results row " + std::to_string(k) + " has " + std::to_string(r.values.size()) +
                           " values; the kind's table has " + std::to_string(S.row_width()));
  if (k >= I.layout.n_samples) throw std::logic_error("results row " + std::to_string(k) + " is beyond the campaign's samples");
  PendingRows& P = I.pending;
  P.index.push_back(k);
  P.status.push_back(static_cast<std::int8_t>(r.status));
  P.wall.push_back(r.wall_seconds);
  std::size_t o = 0;
  for (std::size_t c = 0; c < S.columns.size(); ++c) {
    const std::size_t w = S.columns[c].width;
    P.columns[c].insert(P.columns[c].end(), r.values.begin() + static_cast<long>(o), r.values.begin() + static_cast<long>(o + w));
    o += w;
  }
  auto put_string = [](std::vector<char>& out, const std::string& v, std::size_t length) {
    const std::size_t at = out.size();
    out.resize(at + length, '\0');
    std::memcpy(out.data() + at, v.data(), std::min(v.size(), length - 1));
  };
  put_string(P.message, r.message, kMessageLength);
  put_string(P.event, r.stop_event, kStopEventLength);
  const std::size_t n_out = I.layout.time_days.size();
  for (std::size_t v = 0; v < I.traj.size(); ++v) {
    std::vector<float>& t = P.traj[v];
    const std::size_t at = t.size();
    t.resize(at + n_out, std::numeric_limits<float>::quiet_NaN());
    if (v < r.trajectory.size()) std::copy_n(r.trajectory[v].begin(), std::min(n_out, r.trajectory[v].size()), t.begin() + static_cast<long>(at));
  }
}

void ResultsWriter::store_pending(Impl& I) {
  PendingRows& P = I.pending;
  const ResultSchema& S = I.layout.schema;
  // Ascending index order (the last copy of a row written twice wins), cut into runs.
  std::vector<std::size_t> order(P.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return P.index[a] < P.index[b]; });
  std::vector<std::size_t> keep;
  keep.reserve(order.size());
  for (std::size_t j = 0; j < order.size(); ++j)
    if (j + 1 == order.size() || P.index[order[j + 1]] != P.index[order[j]]) keep.push_back(order[j]);
  RowRuns runs;
  for (std::size_t j : keep) {
    const hsize_t k = P.index[j];
    if (!runs.empty() && runs.back().first + runs.back().second == k) {
      ++runs.back().second;
    } else {
      runs.emplace_back(k, 1);
    }
  }
  const std::size_t n = keep.size();
  auto gather = [&](const auto& src, std::size_t per_row) {
    std::remove_cvref_t<decltype(src)> out(n * per_row);
    for (std::size_t j = 0; j < n; ++j)
      std::copy_n(src.begin() + static_cast<long>(keep[j] * per_row), per_row, out.begin() + static_cast<long>(j * per_row));
    return out;
  };
  for (std::size_t c = 0; c < S.columns.size(); ++c) {
    const std::vector<double> v = gather(P.columns[c], S.columns[c].width);
    if (S.columns[c].type == ColumnType::kFloat64) {
      write_runs(I.columns[c], H5T_NATIVE_DOUBLE, runs, n, v.data());
    } else {
      const std::vector<std::int64_t> ints(v.begin(), v.end());
      write_runs(I.columns[c], H5T_NATIVE_INT64, runs, n, ints.data());  // HDF5 converts to the stored width
    }
  }
  write_runs(I.columns.back(), H5T_NATIVE_DOUBLE, runs, n, gather(P.wall, 1).data());
  write_runs(I.message_ds, I.msg_t, runs, n, gather(P.message, kMessageLength).data());
  write_runs(I.event_ds, I.event_t, runs, n, gather(P.event, kStopEventLength).data());
  const std::size_t n_out = I.layout.time_days.size();
  for (std::size_t v = 0; v < I.traj.size(); ++v) write_runs(I.traj[v], H5T_NATIVE_FLOAT, runs, n, gather(P.traj[v], n_out).data());
  // Data first, then the statuses that make those rows final: a reader never sees a final
  // status before the row's data.
  check(H5Fflush(I.file, H5F_SCOPE_GLOBAL), "flush");
  write_runs(I.status_ds, I.status_t, runs, n, gather(P.status, 1).data());
  check(H5Fflush(I.file, H5F_SCOPE_GLOBAL), "flush");
  P.clear();
}

void ResultsWriter::checkpoint() {
  Impl& I = *impl_;
  if (!I.file.valid() || I.pending.size() == 0) return;
  I.guarded("flush", [&] { store_pending(I); });
}

std::vector<std::int8_t> ResultsWriter::read_statuses(std::size_t begin, std::size_t end) {
  Impl& I = *impl_;
  if (I.pending.size()) throw std::logic_error("ResultsWriter::read_statuses before checkpoint()");
  std::vector<std::int8_t> out(end - begin);
  I.guarded("read back statuses", [&] { read_rows_of(I.status_ds, H5T_NATIVE_INT8, begin, end, out.data()); });
  return out;
}

std::vector<double> ResultsWriter::read_column(const std::string& name, std::size_t begin, std::size_t end) {
  Impl& I = *impl_;
  if (I.pending.size()) throw std::logic_error("ResultsWriter::read_column before checkpoint()");
  const ResultSchema& S = I.layout.schema;
  for (std::size_t c = 0; c < S.columns.size(); ++c) {
    if (S.columns[c].name != name) continue;
    std::vector<double> out((end - begin) * S.columns[c].width);
    I.guarded("read back " + name, [&] { read_rows_of(I.columns[c], H5T_NATIVE_DOUBLE, begin, end, out.data()); });
    return out;
  }
  throw std::logic_error("no result column '" + name + "'");
}

std::vector<double> ResultsWriter::read_values(std::size_t begin, std::size_t end) {
  Impl& I = *impl_;
  if (I.pending.size()) throw std::logic_error("ResultsWriter::read_values before checkpoint()");
  std::vector<double> out;
  I.guarded("read back values", [&] {
    out = interleave_columns(I.layout.schema, end - begin, [&](std::size_t c, std::vector<double>& col) {
      col.resize((end - begin) * I.layout.schema.columns[c].width);
      read_rows_of(I.columns[c], H5T_NATIVE_DOUBLE, begin, end, col.data());
    });
  });
  return out;
}

void ResultsWriter::write_statistics(const std::map<std::string, std::vector<double>>& values) {
  Impl& I = *impl_;
  for (const auto& [name, v] : values)
    if (!I.stats.count(name)) throw std::logic_error("statistic '" + name + "' was not planned");
  I.guarded("write the statistics", [&] {
    for (const auto& [name, v] : values) write_all(I.stats.at(name), H5T_NATIVE_DOUBLE, v.data());
  });
}

void ResultsWriter::close() {
  Impl& I = *impl_;
  if (I.closed || !I.file.valid()) return;
  if (!I.failed) checkpoint();
  I.closed = true;
  I.pending.clear();
  I.stats.clear();
  I.columns.clear();
  I.traj.clear();
  for (H5Handle* h : {&I.status_ds, &I.message_ds, &I.event_ds, &I.status_t, &I.msg_t, &I.event_t}) h->reset();
  if (I.failed) {
    I.file.reset();  // HDF5 tries its last flush here; its failure changes nothing now
    return;
  }
  // Closing flushes what is left: a failure there is a failed write like any other.
  const hid_t f = std::exchange(I.file.id, -1);
  I.guarded("close", [&] { check(H5Fclose(f), "close"); });
}

void ResultsWriter::abandon() { impl_->failed = true; }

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

SensitivityContents read_sensitivity(const std::filesystem::path& path) {
  const H5Handle f = open_for_reading(path);
  SensitivityContents out;
  if (!exists(f, "sensitivity")) return out;
  H5Handle g = checked_handle(H5Gopen2(f, "sensitivity", H5P_DEFAULT), H5Gclose, "open /sensitivity");
  for (const std::string& col : link_names(g, H5_INDEX_NAME)) {
    H5Handle gc(H5Gopen2(g, col.c_str(), H5P_DEFAULT), H5Gclose);
    if (!gc.valid()) continue;  // a dataset of /sensitivity itself
    out.columns.push_back(col);
    if (out.inputs.empty()) {
      H5Handle d = checked_handle(H5Dopen2(gc, "input", H5P_DEFAULT), H5Dclose, "open /sensitivity/" + col + "/input");
      const std::size_t n = static_cast<std::size_t>(dims_of(d).at(0));
      H5Handle t = variable_string_type();
      std::vector<char*> ptrs(n, nullptr);
      check(H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()), "read /sensitivity/" + col + "/input");
      for (char* p : ptrs) out.inputs.emplace_back(p ? p : "");
      H5Handle sp = checked_handle(H5Dget_space(d), H5Sclose, "dataspace");
      H5Dvlen_reclaim(t, sp, H5P_DEFAULT, ptrs.data());
    }
    for (const std::string& name : link_names(gc, H5_INDEX_NAME)) {
      H5Handle d = checked_handle(H5Dopen2(gc, name.c_str(), H5P_DEFAULT), H5Dclose, "open /sensitivity/" + col + "/" + name);
      H5Handle type(H5Dget_type(d), H5Tclose);
      if (H5Tget_class(type) != H5T_FLOAT || H5DSis_scale(d) > 0) continue;  // the scales
      std::size_t count = 1;
      for (hsize_t x : dims_of(d)) count *= static_cast<std::size_t>(x);
      out.values[col + "/" + name] = read_all<double>(gc, name, H5T_NATIVE_DOUBLE, count);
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

namespace {

// A failed HDF5 write of a finished file with the OS reason noted becomes a WriteError.
template <class F>
void as_write(const std::filesystem::path& path, const std::string& doing, F&& step) {
  take_hdf5_os_error();
  try {
    step();
  } catch (const WriteError&) {
    throw;
  } catch (const std::runtime_error& e) {
    const int err = take_hdf5_os_error();
    if (err == 0) throw;
    throw WriteError(path, err, doing + ": " + e.what());
  }
}

void write_table_now(const std::filesystem::path& path, const std::string& group, const std::vector<TableColumn>& columns,
                     const std::vector<FixedDataset>& arrays, const std::string& row_dimension) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  H5Handle f(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
  if (!f.valid()) throw std::runtime_error(path.string() + ": cannot open for writing (is a run still writing it?)");
  if (exists(f, group)) check(H5Ldelete(f, group.c_str(), H5P_DEFAULT), "replace /" + group);
  // Creation order tracked: the table's columns read back in the order written.
  H5Handle gcpl = checked_handle(H5Pcreate(H5P_GROUP_CREATE), H5Pclose, "group property list");
  H5Pset_link_creation_order(gcpl, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
  H5Handle g = checked_handle(H5Gcreate2(f, group.c_str(), H5P_DEFAULT, gcpl, H5P_DEFAULT), H5Gclose, "group " + group);
  attr_double(g, kTableAttribute, 1.0);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const TableColumn& c : columns) {
    const hsize_t n = c.is_string ? c.strings.size() : c.values.size();
    H5Handle d;
    if (c.is_string) {
      H5Handle t = variable_string_type();
      d = make_dataset(g, c.name, t, {n}, {std::max<hsize_t>(n, 1)}, nullptr, false, c.unit);
      std::vector<const char*> ptrs;
      for (const auto& x : c.strings) ptrs.push_back(x.c_str());
      if (n) write_all(d, t, ptrs.data());
    } else {
      d = make_dataset(g, c.name, H5T_NATIVE_DOUBLE, {n}, {std::max<hsize_t>(n, 1)}, &nan, false, c.unit);
      if (n) write_all(d, H5T_NATIVE_DOUBLE, c.values.data());
    }
    if (!c.description.empty()) attr_string(d, "description", c.description);
    attach_index_scales(g, d, c.name, {n}, {row_dimension});
  }
  for (const FixedDataset& a : arrays) {
    std::vector<hsize_t> dims(a.dims.begin(), a.dims.end());
    H5Handle d = make_dataset(g, a.name, H5T_NATIVE_DOUBLE, dims, dims, &nan, true, a.unit);
    if (!a.values.empty()) write_all(d, H5T_NATIVE_DOUBLE, a.values.data());
    if (!a.description.empty()) attr_string(d, "description", a.description);
    attach_index_scales(g, d, a.name, dims, a.dim_names);
  }
  // Closing flushes: checked, so a full disk is reported rather than left in a torn file.
  g.reset();
  gcpl.reset();
  const hid_t id = std::exchange(f.id, -1);
  check(H5Fclose(id), "close");
}

}  // namespace

void write_table(const std::filesystem::path& path, const std::string& group, const std::vector<TableColumn>& columns,
                 const std::vector<FixedDataset>& arrays, const std::string& row_dimension) {
  as_write(path, "write the table /" + group, [&] { write_table_now(path, group, columns, arrays, row_dimension); });
}

void create_table_file(const std::filesystem::path& path, const std::string& group, const std::vector<TableColumn>& columns,
                       const std::map<std::string, std::string>& string_attrs, const std::map<std::string, double>& number_attrs) {
  as_write(path, "create the file", [&] {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    H5Handle f(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
    if (!f.valid()) {
      note_hdf5_failure();
      throw std::runtime_error("cannot create " + path.string());
    }
    for (const auto& [k, v] : string_attrs) attr_string(f, k, v);
    for (const auto& [k, v] : number_attrs) attr_double(f, k, v);
    const hid_t id = std::exchange(f.id, -1);
    check(H5Fclose(id), "close");
  });
  write_table(path, group, columns);
}

std::vector<std::pair<std::string, std::vector<TableColumn>>> read_tables(const std::filesystem::path& path) {
  const H5Handle f = open_for_reading(path);
  std::vector<std::pair<std::string, std::vector<TableColumn>>> out;
  H5Handle root = checked_handle(H5Gopen2(f, "/", H5P_DEFAULT), H5Gclose, "open /");
  for (const std::string& g : link_names(root, H5_INDEX_NAME)) {
    H5Handle grp(H5Gopen2(f, g.c_str(), H5P_DEFAULT), H5Gclose);
    if (!grp.valid() || H5Aexists(grp, kTableAttribute) <= 0) continue;
    std::vector<TableColumn> cols;
    for (const std::string& name : link_names(grp, H5_INDEX_CRT_ORDER)) {
      H5Handle d(H5Dopen2(grp, name.c_str(), H5P_DEFAULT), H5Dclose);
      if (!d.valid()) continue;
      const std::vector<hsize_t> dims = dims_of(d);
      if (dims.size() != 1) continue;  // arrays (e.g. orbit paths) are for plots, not the table
      if (H5DSis_scale(d) > 0) continue;  // the row index (a dimension scale)
      TableColumn c;
      c.name = name;
      c.unit = read_string_attr(d, "units");
      c.description = read_string_attr(d, "description");
      H5Handle t(H5Dget_type(d), H5Tclose);
      if (H5Tget_class(t) == H5T_STRING) {
        c.is_string = true;
        H5Handle mt = variable_string_type();
        std::vector<char*> ptrs(dims[0], nullptr);
        if (dims[0]) check(H5Dread(d, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()), "read " + name);
        for (char* p : ptrs) {
          c.strings.emplace_back(p ? p : "");
          if (p) H5free_memory(p);
        }
      } else {
        c.values = read_all<double>(grp, name, H5T_NATIVE_DOUBLE, dims[0]);
      }
      cols.push_back(std::move(c));
    }
    out.emplace_back(g, std::move(cols));
  }
  return out;
}

}  // namespace perilune::io
