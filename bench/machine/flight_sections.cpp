#include <iomanip>
#include <map>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "bench/machine/measure.hpp"
#include "bench/machine/sections.hpp"
#include "campaigns/campaign.hpp"
#include "campaigns/campaign_runner.hpp"
#include "kinds/lunar/lunar_flight.hpp"
#include "kinds/lunar/lunar_kind.hpp"

namespace perilune::machine_bench {
namespace {

// A 50 km lunar campaign of `samples` inclinations (1, 2, ... deg) at `degree`, with `law`.
std::string campaign_text(double days, int degree, const std::string& law, int samples) {
  std::ostringstream o;
  o << "[campaign]\nname = \"bench\"\nmax_days = " << days << "\n[orbit]\na_km = 1788.0\ne = 0.0005\nraan_deg = 240.0\n"
    << "[gravity]\ndegree = " << degree << "\n[control]\nlaw = \"" << law << "\"\n[output]\ntrajectory_step_min = 0.0\n";
  if (samples > 1) o << "[grid]\n\"orbit.i_deg\" = { start = 1.0, stop = " << samples << ".0, step = 1.0 }\n";
  return o.str();
}

}  // namespace

void propagation_section(bool quick, const io::DataPath& data, std::ostream& out, nlohmann::json& j) {
  std::map<int, double> days_per_cs;
  const double days = quick ? 0.25 : 1.0;
  out << "\npropagation, one uncontrolled 50 km orbit, " << days << " day(s):\n";
  for (int n : {50, 165}) {
    const lunar::LunarCampaign c = lunar::parse_lunar_campaign(campaign_text(days, n, "none", 1), "bench.toml");
    const lunar::LunarModels m(c, data);
    const double c0 = cpu_seconds();
    const auto r = lunar::fly_sample(c, m, 0);
    const double cs = cpu_seconds() - c0;
    days_per_cs[n] = r.lifetime_days / cs;
    out << "  degree " << std::setw(3) << n << ": " << std::setprecision(2) << days_per_cs[n] << " simulated days per core-second ("
        << r.n_force_evals << " force evaluations)\n";
  }
  j["days_per_core_second"] = by_key(days_per_cs);
}

// Core-seconds per maintained simulated day, one cell (20 mN, a = 1788 km, i = 0) flown with
// RKF7(8) at 1e-10 and with stormer_thrust as the 50 km fast presets fly it (20 s, order 6), interleaved (each repeat times both, so
// a neighbour's burst hits one ratio, not one side); exact kernel at the bench's degree.
void maintained_section(bool quick, const io::DataPath& data, std::ostream& out, nlohmann::json& j) {
  const int mdeg = quick ? 20 : 165, mrep = quick ? 3 : 5;
  const double mdays = quick ? 0.5 : 2.0;
  std::vector<double> per_day_st, per_day_rk, speedups;
  for (int r = 0; r < mrep; ++r) {
    double per_day[2] = {0.0, 0.0};
    for (int k = 0; k < 2; ++k) {
      const std::string integ = k == 0 ? "[integrator]\nmethod = \"rkf78\"\ntolerance = 1e-10\n"
                                       : "[integrator]\nmethod = \"stormer_thrust\"\nstep_s = 20.0\norder = 6\n";
      const lunar::LunarCampaign c = lunar::parse_lunar_campaign(campaign_text(mdays, mdeg, "liu2022", 1) + integ, "bench.toml");
      const lunar::LunarModels m(c, data);
      const double c0 = cpu_seconds();
      const auto res = lunar::fly_sample(c, m, 0);
      per_day[k] = (cpu_seconds() - c0) / res.lifetime_days;
    }
    per_day_rk.push_back(per_day[0]);
    per_day_st.push_back(per_day[1]);
    speedups.push_back(per_day[0] / per_day[1]);
  }
  const Spread maint_st = spread_of(per_day_st), maint_rk = spread_of(per_day_rk), maint_speedup = spread_of(speedups);
  out << "\nmaintained propagation, 20 mN, degree " << mdeg << ", " << mdays << " day(s), core-seconds per simulated day:\n"
      << std::setprecision(4) << "  stormer_thrust (20 s, order 6): " << maint_st.median << " (" << maint_st.min << "-" << maint_st.max
      << ")\n  rkf78 (1e-10): " << maint_rk.median << " (" << maint_rk.min << "-" << maint_rk.max
      << ")\n  speed-up: " << spread_text(maint_speedup) << "\n" << std::setprecision(2);

  j["maintained_core_s_per_day"] = spread_json(maint_st);
  j["maintained_core_s_per_day_rkf78"] = spread_json(maint_rk);
  j["maintained_speedup_vs_rkf78"] = spread_json(maint_speedup);
}

void campaign_section(bool quick, const io::DataPath& data, const std::filesystem::path& dir, std::ostream& out, nlohmann::json& j) {
  const int cpus = campaigns::available_cpus();
  const int samples = std::max(8, 8 * cpus);
  const lunar::LunarCampaign pc = lunar::parse_lunar_campaign(campaign_text(quick ? 1.0 : 5.0, 20, "liu2022", samples), "bench.toml");
  const lunar::LunarModels pm(pc, data);
  std::map<int, double> wall, eff;
  std::ostringstream sink_log;
  for (int t = 1; t <= cpus; ++t) {
    campaigns::RunOptions o;
    std::string file = "p";  // (built stepwise: GCC 12 warns falsely on a + chain here)
    file += std::to_string(t);
    file += ".h5";
    o.out = dir / file;
    o.threads = t;
    o.overwrite = true;
    o.progress = campaigns::ProgressMode::kNone;
    wall[t] = campaigns::run_campaign(pc, pm, o, sink_log).wall_seconds;
    eff[t] = wall[1] / (t * wall[t]);
  }
  out << "\ncampaign, " << samples << " maintained samples (degree 20):\n";
  for (int t = 1; t <= cpus; ++t)
    out << "  " << t << " thread(s): " << std::setprecision(2) << wall[t] << " s, " << 60.0 * samples / wall[t]
        << " samples/min, parallel efficiency " << eff[t] << "\n";
  const double rss = peak_rss_mb();  // of this process; the bench/ runs below report their own
  out << "\npeak RSS: " << std::setprecision(1) << rss << " MB\n";

  j["machine"]["cpus"] = cpus;
  j["samples_per_minute"] = 60.0 * samples / wall[cpus];
  j["parallel_efficiency"] = by_key(eff);
  j["peak_rss_mb"] = rss;
}

}  // namespace perilune::machine_bench
