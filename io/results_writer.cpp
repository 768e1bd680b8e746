// ResultsWriter: the results file created from its layout, rows streamed in blocks, checkpoints, statistics.
#include "io/damaged_file.hpp"
#include "io/results_file_internal.hpp"

namespace perilune::io {
using namespace detail;

namespace {

// An analysis group (AnalysisGroupLayout): its per-sample datasets written now and every
// subgroup dataset (NaN until write_statistics), keyed "<group>/<subgroup>/<dataset>".
std::map<std::string, H5Handle> create_analysis_group(hid_t file, const AnalysisGroupLayout& G, std::size_t n, hid_t sample,
                                                      const std::vector<StatScale>& stat_scales) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  H5Handle g = checked_handle(H5Gcreate2(file, G.name.c_str(), H5P_DEFAULT, group_creation_plist(), H5P_DEFAULT), H5Gclose, "group " + G.name);
  for (const auto& [k, v] : G.string_attrs) attr_string(g, k, v);
  for (const auto& [k, v] : G.number_attrs) attr_double(g, k, v);

  const std::int32_t zero = 0;
  const hsize_t chunk = std::min<std::size_t>(std::max<std::size_t>(n, 1), 65536);
  for (const AnalysisGroupLayout::PerSample& ps : G.per_sample) {
    H5Handle d = make_dataset(g, ps.name, H5T_NATIVE_INT32, {n}, {chunk}, &zero, n > 4096, "1");
    if (n) write_all(d, H5T_NATIVE_INT32, ps.values.data());
    attr_string(d, "description", ps.description);
    H5DSattach_scale(d, sample, 0);
  }

  std::map<std::string, H5Handle> out;
  const hsize_t nl = G.labels.size();
  for (const AnalysisGroupLayout::Subgroup& sub : G.subgroups) {
    const std::string path = G.name + "/" + sub.name;
    H5Handle gc = checked_handle(H5Gcreate2(g, sub.name.c_str(), H5P_DEFAULT, group_creation_plist(), H5P_DEFAULT), H5Gclose, "group " + path);
    H5Handle label = string_scale(gc, G.label_scale, G.labels);
    attr_string(label, "description", G.label_description);
    std::vector<H5Handle> grid;
    std::vector<hsize_t> shape;
    for (const std::string& dim : G.grid_dims)
      for (const StatScale& sc : stat_scales)
        if (sc.name == dim) {
          grid.push_back(make_scale(gc, sc.name, sc.values, sc.unit));
          shape.push_back(sc.values.size());
        }
    auto add = [&](const std::string& ds, bool labelled, const std::string& unit) {
      std::vector<hsize_t> sh = shape;
      if (labelled) sh.push_back(nl);
      if (sh.empty()) sh.push_back(1);  // a campaign without a grid: one value
      H5Handle d = make_dataset(gc, ds, H5T_NATIVE_DOUBLE, sh, sh, &nan, false, unit);
      for (std::size_t a = 0; a < grid.size(); ++a) H5DSattach_scale(d, grid[a], static_cast<unsigned>(a));
      if (labelled) H5DSattach_scale(d, label, static_cast<unsigned>(grid.size()));
      out.emplace(path + "/" + ds, std::move(d));
    };
    for (const std::string& ds : G.labelled_datasets) add(ds, true, "1");
    for (const auto& [ds, own_unit] : G.grid_datasets) add(ds, false, own_unit ? sub.unit : "1");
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

  std::map<std::string, H5Handle> column_groups;  // groups of columns outside /results, while creating

  // create(): the file, then each part of the layout in turn.
  void create(const ResultsLayout& L, bool overwrite);
  void create_file(const ResultsLayout& L, bool overwrite);
  hid_t group_of(const std::string& g);
  void create_inputs(const ResultsLayout& L, hid_t sample);
  void create_results(const ResultsLayout& L, hid_t sample, const std::map<std::string, H5Handle>& col_scales);
  void create_trajectories(const ResultsLayout& L, hid_t sample);
  void create_statistics(const ResultsLayout& L);
  void create_fixed(const ResultsLayout& L);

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
    } catch (const DamagedFile&) {  // a source read for the file (a merge's shard), not this write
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

// The file and its root attributes (the newest format: SWMR needs it).
void ResultsWriter::Impl::create_file(const ResultsLayout& L, bool overwrite) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  {
    H5Handle fapl = checked_handle(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "file access list");
    H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
    H5Handle fcpl = file_creation_plist();
    file = H5Handle(H5Fcreate(path.c_str(), overwrite ? H5F_ACC_TRUNC : H5F_ACC_EXCL, fcpl, fapl), H5Fclose);
  }
  if (!file.valid()) {
    note_hdf5_failure();
    throw std::runtime_error("cannot create results file " + path.string());
  }
  for (const auto& [k, v] : L.string_attrs) attr_string(file, k, v);
  for (const auto& [k, v] : L.number_attrs) attr_double(file, k, v);
}

// A group of columns outside /results (e.g. /coverage) or of their scales, made on first use.
hid_t ResultsWriter::Impl::group_of(const std::string& g) {
  if (g.empty()) return file;
  auto it = column_groups.find(g);
  if (it == column_groups.end())
    it = column_groups.emplace(g, checked_handle(H5Gcreate2(file, g.c_str(), H5P_DEFAULT, group_creation_plist(), H5P_DEFAULT), H5Gclose, "group " + g)).first;
  return it->second;
}

// /inputs
void ResultsWriter::Impl::create_inputs(const ResultsLayout& L, hid_t sample) {
  Impl& I = *this;
  const std::size_t n = L.n_samples;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  H5Handle gin = checked_handle(H5Gcreate2(I.file, "inputs", H5P_DEFAULT, group_creation_plist(), H5P_DEFAULT), H5Gclose, "group inputs");
  std::vector<H5Handle> cols;
  for (const InputColumn& col : L.inputs) {
    H5Handle dsx = make_dataset(gin, col.name, H5T_NATIVE_DOUBLE, {n}, {std::min<std::size_t>(n, 65536)}, &nan, n > 4096, col.unit);
    if (!col.values.empty()) write_all(dsx, H5T_NATIVE_DOUBLE, col.values.data());
    if (!col.dispersion.empty()) attr_string(dsx, "dispersion", col.dispersion);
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
void ResultsWriter::Impl::create_results(const ResultsLayout& L, hid_t sample, const std::map<std::string, H5Handle>& col_scales) {
  Impl& I = *this;
  const std::size_t n = L.n_samples;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const ResultSchema& S = L.schema;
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
void ResultsWriter::Impl::create_trajectories(const ResultsLayout& L, hid_t sample) {
  Impl& I = *this;
  const std::size_t n = L.n_samples;
  const ResultSchema& S = L.schema;
  H5Handle gcpl = group_creation_plist(true);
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
void ResultsWriter::Impl::create_statistics(const ResultsLayout& L) {
  Impl& I = *this;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::map<std::string, H5Handle> scales;
  std::map<std::string, std::size_t> sizes;
  H5Handle gst = checked_handle(H5Gcreate2(I.file, "statistics", H5P_DEFAULT, group_creation_plist(), H5P_DEFAULT), H5Gclose, "group statistics");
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

// Groups outside the standard layout (e.g. /tuning): datasets written now, with index scales.
// A dataset read back from an analysis group of the layout (a merge carries every group it
// does not know) is not one: the group is remade from its layout.
void ResultsWriter::Impl::create_fixed(const ResultsLayout& L) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::map<std::string, H5Handle> fixed_groups;
  for (const FixedDataset& fx : L.fixed) {
    if (std::any_of(L.analysis_groups.begin(), L.analysis_groups.end(), [&](const AnalysisGroupLayout& G) { return G.name == fx.group; }))
      continue;
    if (!fixed_groups.count(fx.group))
      fixed_groups.emplace(fx.group, checked_handle(H5Gcreate2(file, fx.group.c_str(), H5P_DEFAULT, group_creation_plist(), H5P_DEFAULT), H5Gclose, "group " + fx.group));
    std::vector<hsize_t> dims(fx.dims.begin(), fx.dims.end());
    H5Handle d = make_dataset(fixed_groups.at(fx.group), fx.name, H5T_NATIVE_DOUBLE, dims, dims, &nan, false, fx.unit);
    if (!fx.values.empty()) write_all(d, H5T_NATIVE_DOUBLE, fx.values.data());
    if (!fx.description.empty()) attr_string(d, "description", fx.description);
    attach_index_scales(fixed_groups.at(fx.group), d, fx.name, dims, fx.dim_names);
  }
}

void ResultsWriter::Impl::create(const ResultsLayout& L, bool overwrite) {
  layout = L;
  create_file(L, overwrite);
  const std::size_t n = L.n_samples;
  std::vector<double> idx(n);
  for (std::size_t k = 0; k < n; ++k) idx[k] = static_cast<double>(k);
  H5Handle sample = make_scale(file, "sample", idx, "");
  std::map<std::string, H5Handle> col_scales;
  for (const ColumnScale& sc : L.schema.scales) {
    H5Handle s = make_scale(group_of(sc.group), sc.name, sc.values, sc.unit);
    if (!sc.names.empty()) attr_strings(s, "names", sc.names);
    for (const auto& [an, av] : sc.double_attrs) attr_doubles(s, an, av);
    col_scales.emplace(sc.name, std::move(s));
  }
  create_inputs(L, sample);
  create_results(L, sample, col_scales);
  create_trajectories(L, sample);
  create_statistics(L);
  for (const AnalysisGroupLayout& G : L.analysis_groups)
    for (auto& [name, d] : create_analysis_group(file, G, n, sample, L.stat_scales)) stats.emplace(name, std::move(d));
  create_fixed(L);
  pending.columns.resize(L.schema.columns.size());
  pending.traj.resize(traj.size());
  column_groups.clear();  // closed now, as every handle of the layout but the datasets written later
  check(H5Fstart_swmr_write(file), "start SWMR write mode");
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
}  // namespace perilune::io
