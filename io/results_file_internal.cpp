#include "io/results_file_internal.hpp"

#include "io/damaged_file.hpp"

namespace perilune::io::detail {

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

namespace {
// Compact up to this many links or attributes (HDF5 moves an attribute over 64 kB to dense
// storage whatever this says).
constexpr unsigned kMaxCompact = 60000, kMinDense = 50000;

void keep_compact(hid_t plist, const char* what) {
  check(H5Pset_link_phase_change(plist, kMaxCompact, kMinDense), std::string("compact links of ") + what);
  check(H5Pset_attr_phase_change(plist, kMaxCompact, kMinDense), std::string("compact attributes of ") + what);
}
}  // namespace

H5Handle group_creation_plist(bool creation_order) {
  H5Handle gcpl = checked_handle(H5Pcreate(H5P_GROUP_CREATE), H5Pclose, "group property list");
  keep_compact(gcpl, "a group");
  if (creation_order) check(H5Pset_link_creation_order(gcpl, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED), "creation order");
  return gcpl;
}

H5Handle file_creation_plist() {
  H5Handle fcpl = checked_handle(H5Pcreate(H5P_FILE_CREATE), H5Pclose, "file creation property list");
  keep_compact(fcpl, "the root group");
  return fcpl;
}

// Chunked dataset with a fill value and a Fletcher-32 checksum; compressed when it is large.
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
    // Fletcher-32 over each stored chunk (after compression: the bytes on disk), verified on
    // every read by HDF5 itself - so by h5py, xarray and HDFView too: a flipped bit in stored
    // rows is an error, never a silently different value. HDF5 takes no filter on
    // variable-length strings (analysis tables' text columns): those stay unfiltered.
    const bool variable = H5Tget_class(type) == H5T_STRING ? H5Tis_variable_str(type) > 0 : H5Tdetect_class(type, H5T_VLEN) > 0;
    if (!variable) H5Pset_fletcher32(dcpl);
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
  // A finished file opens plainly: a metadata block whose checksum fails is then an error at
  // once. Only a file still marked as being written (a live run, or one a killed writer left)
  // needs the SWMR reader, and its retries of a failing metadata read are bounded: by default
  // an SWMR reader tries 100 times with growing sleeps, minutes on a damaged file.
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) {
    H5Handle fapl = checked_handle(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "file access property list");
    check(H5Pset_metadata_read_attempts(fapl, kSwmrMetadataReadAttempts), "metadata read attempts");
    f = H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, fapl);
  }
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
                         const std::vector<std::string>& names) {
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

// A dimension scale of strings (variable-length) holding `values`.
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
  if (H5Dread(ds, memtype, ms, fs, H5P_DEFAULT, out) < 0) {
    note_hdf5_failure();
    char name[256] = "a dataset";
    H5Iget_name(ds, name, sizeof name);
    throw UnreadableRows(name, begin, end);
  }
}
}  // namespace perilune::io::detail
