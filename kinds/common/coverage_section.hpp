#pragma once
// [coverage]: what any kind's trajectories feed into models/coverage (visibility of a
// constellation from surface sites, the study's maps and station series). The kind turns one
// sample into body-frame tracks of its satellites (models::coverage::SampledConstellation);
// this file declares the section's campaign-wide structure, the result columns it adds and
// how one sample fills them. The numeric keys (coverage.mask_deg, coverage.radius_km, and the
// kind's own frame keys) are the kind's, so they can be dispersed and put on a grid.
//
//   [coverage]
//   stations = [{ name = "far_south", lon_deg = 70.0, lat_deg = -30.0 }]   # sites with series
//   grid_deg = 5.0          # map of every site on a lon/lat grid (0: no map)
//   elevation = "direction" # or "topocentric" (models/coverage/elevation.hpp)
//   satellites = 3          # constellation on one orbit, phased by T / N (sets array shapes)
//   series_points = 500     # elevation series per station and satellite (0: none)
//   wrap = false            # runs may continue across the end of the span
//   mask_deg = 0.0          # numeric: visible above this elevation
//   radius_km = 1737.4      # numeric: the body's sphere
//
// Results: /coverage/max_visibility_days, min_satellites, longest_gap_days [sample, lat, lon]
// over the scales /coverage/lat_deg (-90 ... 90) and /coverage/lon_deg (-180 ... 180 - step);
// /coverage/elevation_deg [sample, station, satellite, series_point] with
// /coverage/elevation_time_days [sample, series_point]; in /results the scalars
// coverage_continuous_fraction (cos-weighted share of a cell-centred grid of the same step
// covered without a gap), coverage_never_visible_fraction (the share never seen),
// coverage_satellites_needed (the largest min_satellites of the map's sites that see the orbit),
// coverage_span_days, and per station <name>_max_visibility_days, <name>_longest_gap_days,
// <name>_min_best_elevation_deg, <name>_min_satellites (statistics reduce these).
// With swath = true: /coverage/swath_fraction [sample, swath_days] and the scalars
// swath_covered_fraction (at the end of the flight) and swath_days_to_99_percent.
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "campaigns/campaign_parser.hpp"
#include "campaigns/key_reference.hpp"
#include "io/result_schema.hpp"
#include "models/coverage/visibility.hpp"

namespace perilune::kinds {

struct CoverageStation {
  std::string name;
  double lon_deg = 0.0, lat_deg = 0.0;
};

struct CoverageSettings {
  bool enabled = false;
  std::vector<CoverageStation> stations;
  double grid_deg = 0.0;
  models::coverage::ElevationModel elevation = models::coverage::ElevationModel::kDirection;
  std::string elevation_name = "direction";
  int satellites = 1;
  int series_points = 0;
  bool wrap = false;
  // Swath coverage of a nadir camera (models/coverage/swath.hpp), for kinds that fly one orbit
  // for days (lunar): swath = true, the half-cone is the kind's numeric key
  // coverage.half_cone_deg; cells of swath_cell_deg, the covered fraction every
  // swath_every_days; passes "both", "ascending" or "descending" (the daylight-only variant
  // keeps one direction); the track sampled every record_step_s.
  bool swath = false;
  double swath_cell_deg = 0.25, swath_every_days = 1.0, record_step_s = 20.0;
  std::string swath_passes = "both";
  bool visibility() const { return !stations.empty() || grid_deg > 0; }
  std::vector<double> swath_days(double span_days) const;  // the scale /coverage/swath_days
  std::vector<double> lat_deg() const;  // the map's node grid
  std::vector<double> lon_deg() const;
};

// The section's structure keys (the numeric leaves are the kind's, passed to read them and to
// accept them). Fails naming file, line and key.
// The key reference of the [coverage] keys parse_coverage_section reads itself (the numeric
// leaves are the kind's table's).
std::vector<campaigns::KeyDoc> coverage_key_docs();

void parse_coverage_section(const toml::table& section, campaigns::CampaignParser& p, CoverageSettings& s,
                            const std::vector<std::string>& numeric_leaves);

// The columns and scales [coverage] adds to a kind's schema (nothing when not enabled);
// span_days is the campaign's horizon (the swath fractions' axis).
void add_coverage_columns(const CoverageSettings& s, io::ResultSchema& schema, double span_days = 0.0);

// The swath columns of one sample: the covered fraction at every swath_days value (NaN after
// the flight ended), the final one, and the first time 99 % was covered (NaN if never).
void fill_swath(const std::vector<double>& fraction_at_days, double final_fraction, double days_to_99,
                const io::ResultSchema& schema, double* row);

// The scalar columns a dispersed campaign's /statistics reduces (means, quantiles, intervals).
std::vector<std::string> coverage_metrics(const CoverageSettings& s);

// One sample's values of those columns, written from `first` (the offset of the first
// coverage column) in column order. `times_days` are the sample times of c (for the series).
void fill_coverage(const CoverageSettings& s, const models::coverage::SampledConstellation& c,
                   const models::coverage::VisibilityRule& rule, const io::ResultSchema& schema, double* row);

}  // namespace perilune::kinds
