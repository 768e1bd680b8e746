#include "kinds/common/propagation_status.hpp"
#include "kinds/hill/hill_kind.hpp"

#include "kinds/registry.hpp"

#include <chrono>
#include <cmath>
#include <functional>

#include "campaigns/campaign_parser.hpp"
#include "campaigns/key_table.hpp"
#include "engine/propagator.hpp"
#include "engine/rk_tableaus.hpp"
#include "io/gravity_readers.hpp"
#include "kinds/common/frozen_seeding.hpp"
#include "models/frozen/averaged_zonal_hill.hpp"
#include "models/frozen/hill_zonal_dynamics.hpp"
#include "models/constants.hpp"
#include "models/orbital_elements.hpp"

namespace perilune::hill {
namespace {

using campaigns::Campaign;
using campaigns::Scenario;
using State = models::HillZonalDynamics::State;
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kDeg = M_PI / 180.0;

struct Inputs {
  double max_days = 1096.0, a_km = 1861.0, e = 0.0036, i_deg = 84.0, raan_deg = 0.0, argp_deg = 90.0, mean_anomaly_deg = 0.0;
  double frozen = 0.0, degree = 50, nu_rad_s = 2.0 * M_PI / (27.321661 * 86400.0), tolerance = 1e-12, max_steps = 5e7;
  double sample_min = 10.0;  // cadence of the element averages
};

const campaigns::KeyField<Inputs> kFields[] = {
    {"campaign.max_days", "day", &Inputs::max_days, campaigns::ValidRange::left_open(0, 36500)},
    {"orbit.a_km", "km", &Inputs::a_km, campaigns::ValidRange::open(0, 1e5)},
    {"orbit.e", "1", &Inputs::e, campaigns::ValidRange::right_open(0, 0.9)},
    {"orbit.i_deg", "degree", &Inputs::i_deg, campaigns::ValidRange::open(0, 180)},
    {"orbit.raan_deg", "degree", &Inputs::raan_deg},    {"orbit.argp_deg", "degree", &Inputs::argp_deg},
    {"orbit.mean_anomaly_deg", "degree", &Inputs::mean_anomaly_deg}, {"orbit.frozen", "1", &Inputs::frozen},
    {"model.degree", "1", &Inputs::degree},             {"model.nu_rad_s", "rad/s", &Inputs::nu_rad_s},
    {"model.sample_min", "min", &Inputs::sample_min},   {"integrator.tolerance", "1", &Inputs::tolerance},
    {"integrator.max_steps", "1", &Inputs::max_steps},
};

std::size_t index_of(const std::string& dotted) { return campaigns::key_index_of(kFields, dotted); }
Inputs inputs_of(const Scenario& s) { return campaigns::inputs_of(kFields, s); }

struct Outcome {
  io::SampleStatus status = io::SampleStatus::kPending;
  std::string stop_event, message;
  double lifetime_days = kNaN, mean_a = kNaN, mean_e = kNaN, mean_i = kNaN, mean_w = kNaN, min_alt = kNaN;
  double librating = kNaN, left_frozen_days = kNaN, jacobi_error = kNaN;
  long n_steps = 0, n_evals = 0;
  double wall = 0;
  std::vector<std::vector<float>> trajectory;
};

struct Column {
  io::ResultColumn spec;
  std::function<double(const Outcome&)> get;
};


const std::vector<Column>& table() {
  using io::ColumnType;
  const ColumnType F = ColumnType::kFloat64;
  static const std::vector<Column> t = {
      {io::make_column("lifetime_days", F, "day", "impact time, or max_days", kNaN, true), [](const Outcome& o) { return o.lifetime_days; }},
      {io::make_column("mean_a_km", F, "km", "osculating a averaged over the run", kNaN, true), [](const Outcome& o) { return o.mean_a; }},
      {io::make_column("mean_e", F, "1", "osculating e averaged over the run", kNaN, true), [](const Outcome& o) { return o.mean_e; }},
      {io::make_column("mean_i_deg", F, "degree", "osculating I averaged over the run", kNaN, true), [](const Outcome& o) { return o.mean_i; }},
      {io::make_column("mean_argp_deg", F, "degree", "osculating w averaged over the run (unwrapped from its start)", kNaN, true),
       [](const Outcome& o) { return o.mean_w; }},
      {io::make_column("min_altitude_km", F, "km", "lowest perilune altitude above the reference sphere", kNaN, true), [](const Outcome& o) { return o.min_alt; }},
      {io::make_column("argp_librating", F, "1", "1 when w stayed within 90 deg of its start for the whole run"), [](const Outcome& o) { return o.librating; }},
      {io::make_column("left_frozen_days", F, "day", "first time w left 90 deg of its start (NaN: never)"), [](const Outcome& o) { return o.left_frozen_days; }},
      {io::make_column("jacobi_error", F, "1", "relative change of the rotating-frame Jacobi integral over the run"), [](const Outcome& o) { return o.jacobi_error; }},
      {io::make_column("n_steps", ColumnType::kInt64, "1", "accepted integration steps", 0.0), [](const Outcome& o) { return static_cast<double>(o.n_steps); }},
      {io::make_column("n_force_evals", ColumnType::kInt64, "1", "right-hand-side evaluations", 0.0), [](const Outcome& o) { return static_cast<double>(o.n_evals); }},
  };
  return t;
}

const std::vector<io::TrajectoryVariable> kTrajectory = {
    {"a_km", "km", "osculating semi-major axis"}, {"e", "1", "osculating eccentricity"},
    {"i_deg", "degree", "osculating inclination to the lunar equator"}, {"argp_deg", "degree", "osculating argument of periapsis"},
    {"altitude_km", "km", "altitude above the reference sphere"}};

class HillModels final : public campaigns::KindModels {
 public:
  models::ZonalField field;  // every zonal of the file (truncated per sample by model.degree)
  std::unique_ptr<models::AveragedZonalHill> theory;
  double max_degree = 0;
};

class Impact final : public engine::EventDetector<6> {
 public:
  explicit Impact(double r) : r_(r) {}
  double g(double, const State& y) override { return y.head<3>().norm() - r_; }
  engine::EventAction on_event(double, const State&) override { return engine::EventAction::kStop; }
  double max_check() const override { return 60.0; }

 private:
  double r_;
};

// Osculating elements at the step ends and on a fixed cadence: averages, libration, trajectory.
class Recorder final : public engine::StepHandler<6, 3> {
 public:
  Recorder(const models::HillZonalDynamics& d, double w0, double cadence_s, std::size_t n_out, double out_step_s,
           const std::vector<std::string>& vars)
      : d_(d), w0_(w0), cadence_(cadence_s), n_out_(n_out), out_step_(out_step_s), vars_(vars) {
    traj_.assign(vars.size(), std::vector<float>(n_out, std::nanf("")));
  }
  void on_step(const engine::HermiteSegment<6, 3>& seg) override {
    while (next_t_ <= seg.t1) {
      sample(next_t_, seg(next_t_), false);
      next_t_ += cadence_;
    }
    while (next_out_ < n_out_ && static_cast<double>(next_out_) * out_step_ <= seg.t1) {
      const double t = static_cast<double>(next_out_) * out_step_;
      sample(t, seg(t), true);
      ++next_out_;
    }
  }
  void finish(Outcome& o) const {
    o.mean_a = sa_ / n_, o.mean_e = se_ / n_, o.mean_i = si_ / n_ / kDeg, o.mean_w = sw_ / n_ / kDeg;
    o.min_alt = min_alt_;
    o.librating = std::isnan(left_) ? 1.0 : 0.0;
    o.left_frozen_days = left_ / 86400.0;
    o.trajectory = traj_;
  }

 private:
  void sample(double t, const State& y, bool output) {
    Eigen::Vector3d r, v;
    d_.to_inertial(t, y, r, v);
    const models::OsculatingDetail osc = models::cartesian_to_osculating(r, v, d_.field().mu);
    w_ = std::isnan(w_) ? osc.el.argp : w_ + std::remainder(osc.el.argp - w_, 2 * M_PI);
    const double alt = osc.el.a * (1 - osc.el.e) - d_.field().rho;
    if (output) {
      for (std::size_t k = 0; k < vars_.size(); ++k) {
        const std::string& n = vars_[k];
        const double val = n == "a_km" ? osc.el.a : n == "e" ? osc.el.e : n == "i_deg" ? osc.el.i / kDeg
                         : n == "argp_deg" ? osc.el.argp / kDeg : y.head<3>().norm() - d_.field().rho;
        traj_[k][next_out_] = static_cast<float>(val);
      }
      return;
    }
    sa_ += osc.el.a, se_ += osc.el.e, si_ += osc.el.i, sw_ += w_, ++n_;
    if (std::isnan(min_alt_) || alt < min_alt_) min_alt_ = alt;
    if (std::isnan(left_) && std::abs(std::remainder(w_ - w0_, 2 * M_PI)) > M_PI / 2) left_ = t;
  }
  const models::HillZonalDynamics& d_;
  double w0_, cadence_;
  std::size_t n_out_, next_out_ = 0;
  double out_step_;
  std::vector<std::string> vars_;
  std::vector<std::vector<float>> traj_;
  double next_t_ = 0, w_ = kNaN, sa_ = 0, se_ = 0, si_ = 0, sw_ = 0, min_alt_ = kNaN, left_ = kNaN;
  double n_ = 0;
};

}  // namespace

const std::vector<campaigns::NumericKey>& HillKind::keys() const {
  static const std::vector<campaigns::NumericKey> k = campaigns::numeric_keys_of(kFields);
  return k;
}

std::vector<campaigns::KeyDoc> HillKind::key_docs() const {
  std::vector<campaigns::KeyDoc> docs = campaigns::numeric_key_docs(keys(), {
      {"orbit.a_km", "initial mean semi-major axis"},
      {"orbit.e", "initial mean eccentricity"},
      {"orbit.i_deg", "initial inclination to the lunar equator"},
      {"orbit.raan_deg", "initial node"},
      {"orbit.argp_deg", "initial argument of periapsis"},
      {"orbit.mean_anomaly_deg", "initial mean anomaly"},
      {"orbit.frozen", "true (1): e and argp come from the frozen-orbit theory at the sample's a and i"},
      {"model.degree", "the zonal truncation of the averaged field"},
      {"model.nu_rad_s", "the Earth's mean motion about the Moon (the Hill term)"},
      {"model.sample_min", "the cadence of the element averages"},
      {"integrator.tolerance", "rkf78's relative error tolerance per step"},
      {"integrator.max_steps", "a sample taking more steps ends as failed"},
  });
  const HillSettings d;
  docs.push_back({"orbit.frozen_branch", "string", "", d.frozen_branch, "lowest_e, argp_90, argp_270", false,
                  "frozen = true: which frozen orbit when an (a, i) has several"});
  docs.push_back({"model.file", "string", "", d.model, "a zonal model file in the data path", false, "the zonal coefficients"});
  return docs;
}

void HillKind::parse(const toml::table& root, campaigns::CampaignParser& p, Scenario& s) {
  if (auto* t = root.get("orbit")) {
    const auto& tb = p.table(*t, "orbit");
    p.check_keys(tb, "orbit", {"a_km", "e", "i_deg", "raan_deg", "argp_deg", "mean_anomaly_deg", "frozen", "frozen_branch"});
    p.read_numerics(tb, "orbit", {"a_km", "e", "i_deg", "raan_deg", "argp_deg", "mean_anomaly_deg"}, s);
    if (auto* n = tb.get("frozen")) s[index_of("orbit.frozen")] = kinds::parse_frozen_flag(*n, p);
    if (auto* n = tb.get("frozen_branch")) settings_.frozen_branch = p.string(*n, "orbit.frozen_branch", {"lowest_e", "argp_90", "argp_270"});
  }
  if (auto* t = root.get("model")) {
    const auto& tb = p.table(*t, "model");
    p.check_keys(tb, "model", {"file", "degree", "nu_rad_s", "sample_min"});
    if (auto* n = tb.get("file")) settings_.model = p.string(*n, "model.file");
    p.read_numerics(tb, "model", {"degree", "nu_rad_s", "sample_min"}, s);
  }
  if (auto* t = root.get("integrator")) {
    const auto& tb = p.table(*t, "integrator");
    p.check_keys(tb, "integrator", {"tolerance", "max_steps"});
    p.read_numerics(tb, "integrator", {"tolerance", "max_steps"}, s);
  }
}

std::string HillKind::invalid_start(const Campaign& c, const Scenario& sc) const {
  const Inputs x = inputs_of(sc);
  for (const char* key : {"orbit.a_km", "orbit.e", "orbit.i_deg", "orbit.raan_deg", "orbit.argp_deg", "orbit.mean_anomaly_deg"})
    if (!std::isfinite(sc[index_of(key)])) return "initial element " + std::string(key) + " is not finite: " + c.value_origin(sc, key);
  if (!(x.a_km > 0 && x.e >= 0 && x.e < 1)) return "";  // outside the keys' ranges: campaigns::invalid_sample says so
  const double R = models::constants::kRadiusMoon;
  const double E = models::eccentric_from_mean(std::remainder(x.mean_anomaly_deg * kDeg, 2 * M_PI), x.e);
  const double r0 = x.a_km * (1.0 - x.e * std::cos(E));
  if (r0 > R) return "";
  return "initial altitude " + campaigns::number_text(r0 - R) + " km: the start lies below the " + campaigns::number_text(R) +
         " km reference sphere (" + c.value_origin(sc, "orbit.a_km") + ", " + c.value_origin(sc, "orbit.e") + ")";
}

void HillKind::check(const Scenario& sc, const campaigns::CampaignParser& p) const {
  const Inputs x = inputs_of(sc);
  auto req = [&](bool ok, const char* key, const std::string& msg) { p.require(ok, key, msg); };
  req(x.max_days > 0 && x.max_days <= 36500, "campaign.max_days", "must be in (0, 36500] days");
  req(x.a_km > 0 && x.a_km < 1e5, "orbit.a_km", "must be in (0, 1e5) km");
  req(x.e >= 0 && x.e < 0.9, "orbit.e", "must be in [0, 0.9)");
  req(x.i_deg > 0 && x.i_deg < 180, "orbit.i_deg", "must be in (0, 180) degrees");
  for (const char* key : {"orbit.raan_deg", "orbit.argp_deg", "orbit.mean_anomaly_deg"}) {
    const double ang = sc[index_of(key)];
    req(std::isfinite(ang) && std::abs(ang) <= 720, key, "must be a finite angle within [-720, 720] degrees");
  }
  req(x.frozen == 0.0 || x.frozen == 1.0, "orbit.frozen", "must be true/false (or 1/0)");
  req(x.degree >= 2 && x.degree <= 3000 && x.degree == std::floor(x.degree), "model.degree", "must be an integer in [2, 3000]");
  req(x.nu_rad_s >= 0 && x.nu_rad_s < 1e-3, "model.nu_rad_s", "must be in [0, 1e-3) rad/s (0: no Earth)");
  req(x.sample_min > 0 && x.sample_min <= 1440, "model.sample_min", "must be in (0, 1440] minutes");
  req(x.tolerance > 0 && x.tolerance <= 1e-3, "integrator.tolerance", "must be in (0, 1e-3]");
  req(x.max_steps >= 1 && x.max_steps <= 1e12, "integrator.max_steps", "must be in [1, 1e12]");
}

io::ResultSchema HillKind::schema(const Campaign&) const {
  io::ResultSchema s;
  for (const Column& c : table()) s.columns.push_back(c.spec);
  s.trajectory = kTrajectory;
  s.stop_events = {{"impact", "reached the reference sphere"}, {"max_days", "flew to the campaign horizon"},
                   {"failed", "the propagation failed"}, {"error", "the sample could not be set up (message says why)"},
                   {"invalid_input", "its initial state or a drawn input is not valid (message says which); never flown"}};
  return s;
}

campaigns::StatisticsSpec HillKind::statistics() const {
  campaigns::StatisticsSpec s;
  s.metrics = {"lifetime_days", "mean_e", "min_altitude_km"};
  s.survival_column = "lifetime_days";
  return s;
}

double HillKind::relative_cost(const Campaign&, const Scenario& s) const {
  const Inputs in = inputs_of(s);
  return in.max_days * in.degree * in.degree;
}

double HillKind::core_seconds(const Campaign&, const Scenario& s) const {
  // Measured on the quick preset (tests/python/cost_estimate.py): about 10,600 RKF7(8)
  // evaluations a day at 1e-12 for a 120 km orbit (~880 a revolution), 0.5 us + 36 ns per zonal
  // each (degree 50: 2.3 us); every sample flown to max_days.
  const Inputs in = inputs_of(s);
  const double revs = in.max_days * 86400.0 / (2 * M_PI * std::sqrt(std::pow(in.a_km, 3) / 4902.8));
  return revs * 880.0 * std::pow(1e-12 / in.tolerance, 0.125) * (0.5e-6 + 36e-9 * in.degree);
}

std::unique_ptr<campaigns::KindModels> HillKind::build_models(const Campaign& c, const io::DataPath& data, bool) const {
  auto m = std::make_unique<HillModels>();
  const models::GravityField f = io::load_gravity_model(settings_.model, data);
  m->field.mu = f.mu_km3s2;
  m->field.rho = f.radius_km;
  m->field.cn = f.unnormalized_zonals(f.degree);
  m->max_degree = f.degree;
  for (std::size_t k = 0; k < c.sample_count(); ++k)
    if (inputs_of(c.sample(k)).degree > f.degree)
      throw campaigns::CampaignError(c.path.string() + ": key 'model.degree': " + f.name + " holds zonals to degree " + std::to_string(f.degree));
  if (kinds::wants_frozen(c)) {
    const Inputs b = inputs_of(c.base);
    std::vector<double> cn(m->field.cn.begin(), m->field.cn.begin() + static_cast<long>(b.degree) + 1);
    m->theory = std::make_unique<models::AveragedZonalHill>(f.mu_km3s2, f.radius_km, cn, b.nu_rad_s);
  }
  m->string_attrs = {{"gravity_model", f.name}, {"gravity_sha256", f.sha256}};
  return m;
}

std::vector<io::FixedDataset> HillKind::prepare(Campaign& c, const campaigns::KindModels& m, int, std::ostream& log,
                                                const std::atomic<bool>*) const {
  const auto& hm = dynamic_cast<const HillModels&>(m);
  if (hm.theory) kinds::seed_frozen(c, *hm.theory, settings_.frozen_branch, log);
  return {};
}

io::SampleRow HillKind::fly(const Campaign& c, const campaigns::KindModels& km, const Scenario& s, std::size_t index,
                            const std::atomic<bool>* cancel, bool trajectories) const {
  const auto wall0 = std::chrono::steady_clock::now();
  const auto& m = dynamic_cast<const HillModels&>(km);
  const Inputs in = inputs_of(s);
  models::ZonalField field = m.field;
  field.cn.resize(static_cast<std::size_t>(in.degree) + 1);
  models::HillZonalDynamics dyn(field, in.nu_rad_s);
  // Mean elements as osculating at l = h = 0 (the study's convention): node on the Earth line.
  Eigen::Vector3d r, v;
  models::kepler_to_cartesian({in.a_km, in.e, in.i_deg * kDeg, in.raan_deg * kDeg, in.argp_deg * kDeg, in.mean_anomaly_deg * kDeg},
                              field.mu, r, v);
  const State y0 = dyn.from_inertial(r, v);
  const double c0 = dyn.jacobi(y0);
  Impact impact(field.rho);
  engine::EventDetector<6>* dets[] = {&impact};
  const std::size_t n_out = trajectories ? c.trajectory_length() : 0;
  Recorder rec(dyn, in.argp_deg * kDeg, in.sample_min * 60.0, n_out, c.trajectory_step_min * 60.0, c.trajectory);
  engine::StepHandler<6, 3>* handlers[] = {&rec};
  engine::PropagatorSettings ps;
  ps.tolerance = in.tolerance;
  ps.initial_step = 10.0;
  ps.event_time_tol = 1e-3;
  ps.max_steps = static_cast<long>(in.max_steps);
  ps.cancel = cancel;
  engine::Propagator<engine::Rkf78Tableau, models::HillZonalDynamics> prop(ps);
  const auto out = prop.run(dyn, 0.0, y0, in.max_days * 86400.0, dets, handlers);
  Outcome o;
  o.n_steps = out.stats.n_steps, o.n_evals = out.stats.n_evals;
  o.lifetime_days = out.t / 86400.0;
  const kinds::StopOutcome stop =
      kinds::stop_outcome(out, [](int) -> kinds::StopOutcome { return {io::SampleStatus::kImpact, "impact", ""}; });
  o.status = stop.status, o.stop_event = stop.stop_event, o.message = stop.message;
  rec.finish(o);
  o.jacobi_error = dyn.jacobi(out.y) / c0 - 1.0;
  io::SampleRow row;
  row.index = index;
  row.status = o.status;
  row.stop_event = o.stop_event;
  row.message = o.message;
  for (const Column& col : table()) row.values.push_back(col.get(o));
  row.trajectory = o.trajectory;
  row.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return row;
}

}  // namespace perilune::hill

// Registers the kind under [campaign] kind = "hill" (kinds/registry.hpp).
PERILUNE_REGISTER_KIND(registered_hill_kind, "hill", perilune::hill::HillKind)
