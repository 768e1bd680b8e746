#include "io/results_file.hpp"

#include <hdf5.h>
#include <hdf5_hl.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace perilune::io {
namespace {

constexpr std::size_t kMessageLength = 256;
const char* const kScalarResults[][2] = {
    {"lifetime_days", "day"},        {"fuel_depleted_days", "day"},  {"maintenance_days", "day"},
    {"fuel_used_kg", "kg"},          {"thrust_time_days", "day"},    {"min_altitude_km", "km"},
    {"max_altitude_km", "km"},       {"e_below_fraction", "1"},      {"wall_seconds", "s"},
    {"out_of_band_fraction", "1"},
};

void check(herr_t st, const std::string& what) {
  if (st < 0) throw std::runtime_error("HDF5: " + what + " failed");
}
hid_t checked(hid_t id, const std::string& what) {
  if (id < 0) throw std::runtime_error("HDF5: " + what + " failed");
  return id;
}

void attr_string(hid_t obj, const char* name, const std::string& value) {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  hid_t sp = H5Screate(H5S_SCALAR);
  hid_t a = checked(H5Acreate2(obj, name, t, sp, H5P_DEFAULT, H5P_DEFAULT), std::string("attribute ") + name);
  const char* p = value.c_str();
  check(H5Awrite(a, t, &p), std::string("write attribute ") + name);
  H5Aclose(a);
  H5Sclose(sp);
  H5Tclose(t);
}

void attr_double(hid_t obj, const char* name, double v) {
  hid_t sp = H5Screate(H5S_SCALAR);
  hid_t a = checked(H5Acreate2(obj, name, H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT), name);
  H5Awrite(a, H5T_NATIVE_DOUBLE, &v);
  H5Aclose(a);
  H5Sclose(sp);
}

void attr_doubles(hid_t obj, const char* name, const std::vector<double>& v) {
  const hsize_t n = v.size();
  hid_t sp = H5Screate_simple(1, &n, nullptr);
  hid_t a = checked(H5Acreate2(obj, name, H5T_NATIVE_DOUBLE, sp, H5P_DEFAULT, H5P_DEFAULT), name);
  H5Awrite(a, H5T_NATIVE_DOUBLE, v.data());
  H5Aclose(a);
  H5Sclose(sp);
}

void attr_strings(hid_t obj, const char* name, const std::vector<std::string>& v) {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, H5T_VARIABLE);
  H5Tset_cset(t, H5T_CSET_UTF8);
  const hsize_t n = v.size();
  hid_t sp = n ? H5Screate_simple(1, &n, nullptr) : H5Screate(H5S_NULL);
  hid_t a = checked(H5Acreate2(obj, name, t, sp, H5P_DEFAULT, H5P_DEFAULT), name);
  std::vector<const char*> ptrs;
  for (const auto& s : v) ptrs.push_back(s.c_str());
  if (n) H5Awrite(a, t, ptrs.data());
  H5Aclose(a);
  H5Sclose(sp);
  H5Tclose(t);
}

// Chunked dataset with a fill value; compressed when it is large.
hid_t make_dataset(hid_t group, const char* name, hid_t type, std::vector<hsize_t> dims,
                   std::vector<hsize_t> chunk, const void* fill, bool compress, const char* unit) {
  std::vector<hsize_t> maxdims = dims;
  hid_t sp = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), maxdims.data());
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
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
  hid_t ds = checked(H5Dcreate2(group, name, type, sp, H5P_DEFAULT, dcpl, H5P_DEFAULT), std::string("create dataset ") + name);
  H5Pclose(dcpl);
  H5Sclose(sp);
  if (unit) attr_string(ds, "units", unit);
  return ds;
}

void write_all(hid_t ds, hid_t memtype, const void* data) {
  check(H5Dwrite(ds, memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "write");
}

// Writes `count` elements at row `row` (row-major: one full row of a [n, ...] dataset).
void write_row(hid_t ds, hid_t memtype, std::size_t row, const void* data) {
  hid_t fs = H5Dget_space(ds);
  const int rank = H5Sget_simple_extent_ndims(fs);
  std::vector<hsize_t> dims(rank), start(rank, 0), count(rank);
  H5Sget_simple_extent_dims(fs, dims.data(), nullptr);
  start[0] = row;
  count = dims;
  count[0] = 1;
  hsize_t n = 1;
  for (int k = 1; k < rank; ++k) n *= dims[k];
  if (n == 0) {
    H5Sclose(fs);
    return;
  }
  H5Sselect_hyperslab(fs, H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr);
  hid_t ms = H5Screate_simple(1, &n, nullptr);
  check(H5Dwrite(ds, memtype, ms, fs, H5P_DEFAULT, data), "write row");
  H5Sclose(ms);
  H5Sclose(fs);
}

hid_t status_enum_type() {
  hid_t t = H5Tenum_create(H5T_NATIVE_INT8);
  const char* names[] = {"pending", "impact", "max_duration", "failed"};
  for (std::int8_t v = 0; v < 4; ++v) H5Tenum_insert(t, names[v], &v);
  return t;
}

// A root attribute as text (strings as they are, numbers with %.17g); "" when absent.
std::string attr_text(hid_t f, const char* name);

// float64 dataset `name` of n elements (NaN-filled when the file predates it).
std::vector<double> read_column(hid_t f, const std::string& name, std::size_t n);

// Opens a results file for reading, as a SWMR reader when it is being (or was last) written
// in SWMR mode, so a file left by a killed writer is readable.
hid_t open_for_reading(const std::filesystem::path& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, H5P_DEFAULT);
  if (f < 0) f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw std::runtime_error(path.string() + ": not a readable HDF5 results file");
  return f;
}

hid_t message_type() {
  hid_t t = H5Tcopy(H5T_C_S1);
  H5Tset_size(t, kMessageLength);
  H5Tset_strpad(t, H5T_STR_NULLTERM);
  return t;
}

hid_t make_scale(hid_t group, const char* name, const std::vector<double>& values, const char* unit) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  hid_t ds = make_dataset(group, name, H5T_NATIVE_DOUBLE, {values.size()}, {values.size()}, &nan, false, unit);
  if (!values.empty()) write_all(ds, H5T_NATIVE_DOUBLE, values.data());
  check(H5DSset_scale(ds, name), "set dimension scale");
  return ds;
}

}  // namespace

std::string trajectory_unit(const std::string& v) {
  if (v == "altitude_km" || v == "a_km" || v == "x_km" || v == "y_km" || v == "z_km") return "km";
  if (v == "i_deg" || v == "raan_deg" || v == "argp_deg") return "degree";
  if (v == "mass_kg") return "kg";
  return "1";
}

struct ResultsWriter::Impl {
  hid_t file = -1;
  ResultsLayout layout;
  hid_t status_t = -1, msg_t = -1;
  std::map<std::string, hid_t> ds;  // results datasets by name
  std::vector<hid_t> traj;
  std::map<std::string, hid_t> stats;
  std::vector<std::pair<std::size_t, std::int8_t>> unpublished;  // rows whose status waits
  bool closed = false;

  hid_t d(const std::string& name) { return ds.at(name); }
};

ResultsWriter::ResultsWriter(const std::filesystem::path& path, const ResultsLayout& L, bool overwrite)
    : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.layout = L;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
  I.file = H5Fcreate(path.c_str(), overwrite ? H5F_ACC_TRUNC : H5F_ACC_EXCL, H5P_DEFAULT, fapl);
  H5Pclose(fapl);
  if (I.file < 0) throw std::runtime_error("cannot create results file " + path.string());
  const std::size_t n = L.n_samples;
  const double nan = std::numeric_limits<double>::quiet_NaN();

  for (const auto& [k, v] : L.string_attrs) attr_string(I.file, k.c_str(), v);
  for (const auto& [k, v] : L.number_attrs) attr_double(I.file, k.c_str(), v);

  std::vector<double> idx(n);
  for (std::size_t k = 0; k < n; ++k) idx[k] = static_cast<double>(k);
  hid_t sample = make_scale(I.file, "sample", idx, nullptr);
  const std::size_t nbins = L.histogram_edges_km.size() - 1;
  std::vector<double> bin_mid(nbins);
  for (std::size_t b = 0; b < nbins; ++b) bin_mid[b] = static_cast<double>(b);
  hid_t bin_scale = make_scale(I.file, "altitude_bin", bin_mid, nullptr);
  attr_doubles(bin_scale, "bin_edges_km", L.histogram_edges_km);
  hid_t weight_scale = make_scale(I.file, "weight_component", {0, 1, 2}, nullptr);
  hid_t fuel_scale = make_scale(I.file, "fuel_fraction_pct", {1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, "percent");
  attr_strings(weight_scale, "names", {"W_a", "W_e", "W_i"});

  // /inputs
  hid_t gin = H5Gcreate2(I.file, "inputs", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  for (const InputColumn& col : L.inputs) {
    hid_t dsx = make_dataset(gin, col.name.c_str(), H5T_NATIVE_DOUBLE, {n}, {std::min<std::size_t>(n, 65536)}, &nan, n > 4096, col.unit.c_str());
    write_all(dsx, H5T_NATIVE_DOUBLE, col.values.data());
    H5DSattach_scale(dsx, sample, 0);
    H5Dclose(dsx);
  }
  {
    const std::size_t na = L.grid_axes.size();
    std::vector<std::int32_t> gi(n * std::max<std::size_t>(na, 1), 0);
    for (std::size_t s = 0; s < n && na; ++s)
      for (std::size_t a = 0; a < na; ++a) gi[s * na + a] = L.grid_index[s][a];
    const std::int32_t zero = 0;
    hid_t g = make_dataset(gin, "grid_index", H5T_NATIVE_INT32, {n, std::max<std::size_t>(na, 1)}, {std::min<std::size_t>(n, 65536), std::max<std::size_t>(na, 1)}, &zero, false, "1");
    write_all(g, H5T_NATIVE_INT32, gi.data());
    attr_strings(g, "axes", L.grid_axes);
    H5DSattach_scale(g, sample, 0);
    H5Dclose(g);
  }
  H5Gclose(gin);

  // /results
  hid_t gres = H5Gcreate2(I.file, "results", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  const hsize_t rchunk = std::min<std::size_t>(std::max<std::size_t>(n, 1), 1024);
  I.status_t = status_enum_type();
  I.msg_t = message_type();
  const std::int8_t pending = 0;
  I.ds["status"] = make_dataset(gres, "status", I.status_t, {n}, {rchunk}, &pending, false, nullptr);
  attr_string(I.ds["status"], "description", "pending 0, impact 1, max_duration 2, failed 3; a row is final once not pending");
  for (const auto& sr : kScalarResults) I.ds[sr[0]] = make_dataset(gres, sr[0], H5T_NATIVE_DOUBLE, {n}, {rchunk}, &nan, false, sr[1]);
  const std::int32_t zi = 0;
  const std::int64_t zl = 0;
  I.ds["burn_count"] = make_dataset(gres, "burn_count", H5T_NATIVE_INT32, {n}, {rchunk}, &zi, false, "1");
  I.ds["n_steps"] = make_dataset(gres, "n_steps", H5T_NATIVE_INT64, {n}, {rchunk}, &zl, false, "1");
  I.ds["n_force_evals"] = make_dataset(gres, "n_force_evals", H5T_NATIVE_INT64, {n}, {rchunk}, &zl, false, "1");
  char empty[kMessageLength] = {};
  I.ds["message"] = make_dataset(gres, "message", I.msg_t, {n}, {rchunk}, empty, false, nullptr);
  I.ds["altitude_fraction"] = make_dataset(gres, "altitude_fraction", H5T_NATIVE_DOUBLE, {n, nbins}, {rchunk, nbins}, &nan, false, "1");
  attr_doubles(I.ds["altitude_fraction"], "bin_edges_km", L.histogram_edges_km);
  I.ds["control_weights"] = make_dataset(gres, "control_weights", H5T_NATIVE_DOUBLE, {n, 3}, {rchunk, 3}, &nan, false, "km^-2, 1, rad^-2");
  I.ds["days_at_fuel_fraction"] = make_dataset(gres, "days_at_fuel_fraction", H5T_NATIVE_DOUBLE, {n, 10}, {rchunk, 10}, &nan, false, "day");
  attr_string(I.ds["days_at_fuel_fraction"], "description", "column k: day at which (k+1)% of the initial mass had been burnt");
  for (auto& [name, id] : I.ds) H5DSattach_scale(id, sample, 0);
  H5DSattach_scale(I.ds["altitude_fraction"], bin_scale, 1);
  H5DSattach_scale(I.ds["control_weights"], weight_scale, 1);
  H5DSattach_scale(I.ds["days_at_fuel_fraction"], fuel_scale, 1);
  H5Gclose(gres);

  // /trajectories
  // Creation order is tracked so readers get the variables in the campaign's order.
  hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
  H5Pset_link_creation_order(gcpl, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
  hid_t gtr = H5Gcreate2(I.file, "trajectories", H5P_DEFAULT, gcpl, H5P_DEFAULT);
  H5Pclose(gcpl);
  hid_t time = make_scale(gtr, "time_days", L.time_days, "day");
  const float fnan = std::numeric_limits<float>::quiet_NaN();
  for (const std::string& v : L.trajectory_vars) {
    hid_t t = make_dataset(gtr, v.c_str(), H5T_NATIVE_FLOAT, {n, L.time_days.size()}, {1, L.time_days.size()}, &fnan, true, trajectory_unit(v).c_str());
    H5DSattach_scale(t, sample, 0);
    if (!L.time_days.empty()) H5DSattach_scale(t, time, 1);
    I.traj.push_back(t);
  }
  H5Dclose(time);
  H5Gclose(gtr);

  // /statistics: datasets over their scales, filled by write_statistics().
  hid_t gst = H5Gcreate2(I.file, "statistics", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  {
    std::map<std::string, hid_t> scales;
    std::map<std::string, std::size_t> sizes;
    for (const StatScale& sc : L.stat_scales) {
      scales[sc.name] = make_scale(gst, sc.name.c_str(), sc.values, sc.unit.c_str());
      sizes[sc.name] = sc.values.size();
    }
    for (const StatSpec& sp : L.stat_specs) {
      std::vector<hsize_t> shape;
      for (const std::string& d : sp.dims) shape.push_back(sizes.at(d));
      hid_t sd = make_dataset(gst, sp.name.c_str(), H5T_NATIVE_DOUBLE, shape, shape, &nan, false, sp.unit.c_str());
      for (std::size_t a2 = 0; a2 < sp.dims.size(); ++a2) H5DSattach_scale(sd, scales.at(sp.dims[a2]), static_cast<unsigned>(a2));
      I.stats[sp.name] = sd;
    }
    for (auto& [name, id] : scales) H5Dclose(id);
  }
  H5Gclose(gst);
  H5Dclose(sample);
  H5Dclose(bin_scale);
  H5Dclose(weight_scale);
  H5Dclose(fuel_scale);

  std::map<std::string, hid_t> fixed_groups;
  for (const FixedDataset& fx : L.fixed) {
    if (!fixed_groups.count(fx.group))
      fixed_groups[fx.group] = H5Gcreate2(I.file, fx.group.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    std::vector<hsize_t> dims(fx.dims.begin(), fx.dims.end());
    hid_t d = make_dataset(fixed_groups[fx.group], fx.name.c_str(), H5T_NATIVE_DOUBLE, dims, dims, &nan, false, fx.unit.c_str());
    if (!fx.values.empty()) write_all(d, H5T_NATIVE_DOUBLE, fx.values.data());
    if (!fx.description.empty()) attr_string(d, "description", fx.description);
    H5Dclose(d);
  }
  for (auto& [name, g] : fixed_groups) H5Gclose(g);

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
  const std::map<std::string, double> scalars = {
      {"lifetime_days", r.lifetime_days},       {"fuel_depleted_days", r.fuel_depleted_days},
      {"maintenance_days", r.maintenance_days}, {"fuel_used_kg", r.fuel_used_kg},
      {"thrust_time_days", r.thrust_time_days}, {"min_altitude_km", r.min_altitude_km},
      {"max_altitude_km", r.max_altitude_km},   {"e_below_fraction", r.e_below_fraction},
      {"wall_seconds", r.wall_seconds},         {"out_of_band_fraction", r.out_of_band_fraction}};
  for (const auto& [name, v] : scalars) write_row(I.d(name), H5T_NATIVE_DOUBLE, k, &v);
  write_row(I.d("burn_count"), H5T_NATIVE_INT32, k, &r.burn_count);
  write_row(I.d("n_steps"), H5T_NATIVE_INT64, k, &r.n_steps);
  write_row(I.d("n_force_evals"), H5T_NATIVE_INT64, k, &r.n_force_evals);
  char msg[kMessageLength] = {};
  std::strncpy(msg, r.message.c_str(), kMessageLength - 1);
  write_row(I.d("message"), I.msg_t, k, msg);
  if (!r.altitude_fraction.empty()) write_row(I.d("altitude_fraction"), H5T_NATIVE_DOUBLE, k, r.altitude_fraction.data());
  write_row(I.d("control_weights"), H5T_NATIVE_DOUBLE, k, r.control_weights.data());
  write_row(I.d("days_at_fuel_fraction"), H5T_NATIVE_DOUBLE, k, r.days_at_fuel_fraction.data());
  for (std::size_t v = 0; v < I.traj.size() && v < r.trajectory.size(); ++v)
    write_row(I.traj[v], H5T_NATIVE_FLOAT, k, r.trajectory[v].data());
  I.unpublished.emplace_back(k, static_cast<std::int8_t>(r.status));
}

void ResultsWriter::checkpoint() {
  Impl& I = *impl_;
  if (I.file < 0 || I.unpublished.empty()) return;
  // Data first, then the statuses that make those rows final: a reader never sees a final
  // status before the row's data.
  check(H5Fflush(I.file, H5F_SCOPE_GLOBAL), "flush");
  for (const auto& [row, st] : I.unpublished) write_row(I.d("status"), I.status_t, row, &st);
  I.unpublished.clear();
  check(H5Fflush(I.file, H5F_SCOPE_GLOBAL), "flush");
}

void ResultsWriter::write_statistics(const std::map<std::string, std::vector<double>>& values) {
  Impl& I = *impl_;
  for (const auto& [name, v] : values) {
    auto it = I.stats.find(name);
    if (it == I.stats.end()) throw std::logic_error("statistic '" + name + "' was not planned");
    write_all(it->second, H5T_NATIVE_DOUBLE, v.data());
  }
}

void ResultsWriter::close() {
  Impl& I = *impl_;
  if (I.closed || I.file < 0) return;
  checkpoint();
  I.closed = true;
  for (auto& [name, id] : I.stats) H5Dclose(id);
  for (auto& [name, id] : I.ds) H5Dclose(id);
  for (hid_t t : I.traj) H5Dclose(t);
  H5Tclose(I.status_t);
  H5Tclose(I.msg_t);
  H5Fclose(I.file);
  I.file = -1;
}

ResultsSummary read_results_summary(const std::filesystem::path& path) {
  const hid_t f = open_for_reading(path);
  ResultsSummary s;
  auto read_str_attr = [&](const char* name) { return attr_text(f, name); };
  for (const char* k : {"format", "format_version", "software_version", "created_utc", "campaign_name",
                        "campaign_sha256", "seed", "n_samples", "gravity_model", "gravity_degree", "gravity_sha256"})
    s.attrs[k] = read_str_attr(k);
  if (s.attrs["format"] != "perilune-campaign") {
    H5Fclose(f);
    throw std::runtime_error(path.string() + ": not a Perilune results file (root attribute format != perilune-campaign)");
  }
  s.n_samples = static_cast<std::size_t>(std::stod(s.attrs["n_samples"]));
  auto read_doubles = [&](const std::string& name) { return read_column(f, name, s.n_samples); };
  hid_t gin = H5Gopen2(f, "inputs", H5P_DEFAULT);
  H5G_info_t info;
  H5Gget_info(gin, &info);
  for (hsize_t k = 0; k < info.nlinks; ++k) {
    char name[256];
    H5Lget_name_by_idx(gin, ".", H5_INDEX_NAME, H5_ITER_INC, k, name, sizeof name, H5P_DEFAULT);
    if (std::string(name) == "grid_index") continue;
    s.input_names.push_back(name);
    s.inputs.push_back(read_doubles(std::string("inputs/") + name));
  }
  H5Gclose(gin);
  for (const auto& sr : kScalarResults) s.results[sr[0]] = read_doubles(std::string("results/") + sr[0]);
  s.results["burn_count"] = read_doubles("results/burn_count");
  {
    s.status.assign(s.n_samples, 0);
    std::vector<std::int8_t> st(s.n_samples, 0);
    hid_t d = H5Dopen2(f, "results/status", H5P_DEFAULT);
    if (s.n_samples) H5Dread(d, H5T_NATIVE_INT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, st.data());
    H5Dclose(d);
    for (std::size_t k = 0; k < s.n_samples; ++k) s.status[k] = st[k];
  }
  {
    hid_t d = H5Dopen2(f, "results/message", H5P_DEFAULT);
    hid_t t = message_type();
    std::vector<char> buf(s.n_samples * kMessageLength, 0);
    if (s.n_samples) H5Dread(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data());
    for (std::size_t k = 0; k < s.n_samples; ++k)
      s.messages.emplace_back(buf.data() + k * kMessageLength, strnlen(buf.data() + k * kMessageLength, kMessageLength));
    H5Tclose(t);
    H5Dclose(d);
  }
  H5Fclose(f);
  return s;
}

}  // namespace perilune::io

namespace perilune::io {
namespace {

std::vector<double> read_column(hid_t f, const std::string& name, std::size_t n) {
  std::vector<double> v(n, std::numeric_limits<double>::quiet_NaN());
  // A column added after a file was written (format 1 has grown) reads as unknown.
  if (H5Lexists(f, name.c_str(), H5P_DEFAULT) <= 0) return v;
  hid_t d = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
  if (d < 0) throw std::runtime_error("results file: cannot open " + name);
  if (n) H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Dclose(d);
  return v;
}

template <class T>
std::vector<T> read_typed(hid_t f, const std::string& name, hid_t memtype, std::size_t count) {
  std::vector<T> v(count);
  hid_t d = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
  if (d < 0) throw std::runtime_error("results file lacks " + name);
  if (count) H5Dread(d, memtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Dclose(d);
  return v;
}

std::string attr_text(hid_t f, const char* name) {
  if (H5Aexists(f, name) <= 0) return "";
  hid_t a = H5Aopen(f, name, H5P_DEFAULT);
  hid_t t = H5Aget_type(a);
  std::string out;
  if (H5Tget_class(t) == H5T_STRING && H5Tis_variable_str(t) > 0) {
    char* p = nullptr;
    hid_t mt = H5Tcopy(H5T_C_S1);
    H5Tset_size(mt, H5T_VARIABLE);
    H5Tset_cset(mt, H5Tget_cset(t));
    if (H5Aread(a, mt, &p) >= 0 && p) {
      out = p;
      H5free_memory(p);
    }
    H5Tclose(mt);
  } else if (H5Tget_class(t) == H5T_FLOAT || H5Tget_class(t) == H5T_INTEGER) {
    double v = 0;
    H5Aread(a, H5T_NATIVE_DOUBLE, &v);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    out = buf;
  }
  H5Tclose(t);
  H5Aclose(a);
  return out;
}

}  // namespace

ResultsContents read_results_rows(const std::filesystem::path& path) {
  const hid_t f = open_for_reading(path);
  ResultsContents c;
  try {
    for (const char* k : {"format", "campaign_sha256", "campaign_toml", "gravity_model", "gravity_sha256", "n_samples", "campaign_name"})
      c.attrs[k] = attr_text(f, k);
    if (c.attrs["format"] != "perilune-campaign") throw std::runtime_error(path.string() + ": not a Perilune results file");
    const std::size_t n = static_cast<std::size_t>(std::stod(c.attrs["n_samples"]));
    c.n_samples = n;
    const auto status = read_typed<std::int8_t>(f, "results/status", H5T_NATIVE_INT8, n);
    std::map<std::string, std::vector<double>> cols;
    for (const auto& sr : kScalarResults) cols[sr[0]] = read_column(f, std::string("results/") + sr[0], n);
    const auto burns = read_typed<std::int32_t>(f, "results/burn_count", H5T_NATIVE_INT32, n);
    const auto steps = read_typed<std::int64_t>(f, "results/n_steps", H5T_NATIVE_INT64, n);
    const auto evals = read_typed<std::int64_t>(f, "results/n_force_evals", H5T_NATIVE_INT64, n);
    const auto weights = read_typed<double>(f, "results/control_weights", H5T_NATIVE_DOUBLE, n * 3);
    const auto fuel_days = read_typed<double>(f, "results/days_at_fuel_fraction", H5T_NATIVE_DOUBLE, n * 10);
    hid_t msg_t = message_type();
    const auto msgs = read_typed<char>(f, "results/message", msg_t, n * kMessageLength);
    H5Tclose(msg_t);
    hid_t af = H5Dopen2(f, "results/altitude_fraction", H5P_DEFAULT);
    hid_t afs = H5Dget_space(af);
    hsize_t afd[2] = {0, 0};
    H5Sget_simple_extent_dims(afs, afd, nullptr);
    H5Sclose(afs);
    H5Dclose(af);
    const auto alt = read_typed<double>(f, "results/altitude_fraction", H5T_NATIVE_DOUBLE, n * afd[1]);
    // trajectory variables in creation order (the campaign's order)
    std::vector<std::string> vars;
    hid_t gtr = H5Gopen2(f, "trajectories", H5P_DEFAULT);
    H5G_info_t info;
    H5Gget_info(gtr, &info);
    std::size_t n_out = 0;
    for (hsize_t k = 0; k < info.nlinks; ++k) {
      char name[256];
      H5Lget_name_by_idx(gtr, ".", H5_INDEX_CRT_ORDER, H5_ITER_INC, k, name, sizeof name, H5P_DEFAULT);
      if (std::string(name) == "time_days") continue;
      vars.push_back(name);
    }
    {
      hid_t t = H5Dopen2(gtr, "time_days", H5P_DEFAULT);
      hid_t sp = H5Dget_space(t);
      hsize_t d = 0;
      H5Sget_simple_extent_dims(sp, &d, nullptr);
      n_out = d;
      H5Sclose(sp);
      H5Dclose(t);
    }
    std::vector<hid_t> tds;
    for (const auto& v : vars) tds.push_back(H5Dopen2(gtr, v.c_str(), H5P_DEFAULT));
    for (std::size_t k = 0; k < n; ++k) {
      if (status[k] == 0) continue;
      SampleRow r;
      r.index = k;
      r.status = static_cast<SampleStatus>(status[k]);
      r.lifetime_days = cols["lifetime_days"][k];
      r.fuel_depleted_days = cols["fuel_depleted_days"][k];
      r.maintenance_days = cols["maintenance_days"][k];
      r.fuel_used_kg = cols["fuel_used_kg"][k];
      r.thrust_time_days = cols["thrust_time_days"][k];
      r.min_altitude_km = cols["min_altitude_km"][k];
      r.max_altitude_km = cols["max_altitude_km"][k];
      r.e_below_fraction = cols["e_below_fraction"][k];
      r.wall_seconds = cols["wall_seconds"][k];
      r.out_of_band_fraction = cols["out_of_band_fraction"][k];
      r.burn_count = burns[k];
      r.n_steps = steps[k];
      r.n_force_evals = evals[k];
      r.control_weights = {weights[3 * k], weights[3 * k + 1], weights[3 * k + 2]};
      for (std::size_t q = 0; q < 10; ++q) r.days_at_fuel_fraction[q] = fuel_days[10 * k + q];
      r.message = std::string(msgs.data() + k * kMessageLength, strnlen(msgs.data() + k * kMessageLength, kMessageLength));
      r.altitude_fraction.assign(alt.begin() + static_cast<long>(k * afd[1]), alt.begin() + static_cast<long>((k + 1) * afd[1]));
      for (hid_t td : tds) {
        std::vector<float> row(n_out);
        hid_t fs = H5Dget_space(td);
        hsize_t start[2] = {k, 0}, count[2] = {1, n_out};
        H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, nullptr, count, nullptr);
        hsize_t m = n_out;
        hid_t ms = H5Screate_simple(1, &m, nullptr);
        if (n_out) H5Dread(td, H5T_NATIVE_FLOAT, ms, fs, H5P_DEFAULT, row.data());
        H5Sclose(ms);
        H5Sclose(fs);
        r.trajectory.push_back(std::move(row));
      }
      c.rows.push_back(std::move(r));
    }
    for (hid_t td : tds) H5Dclose(td);
    H5Gclose(gtr);
  } catch (...) {
    H5Fclose(f);
    throw;
  }
  H5Fclose(f);
  return c;
}

}  // namespace perilune::io
