#pragma once
// A surrogate of an exact spherical-harmonic field over the thin shell a campaign flies
// through, built once, shared read-only by every thread.
//
// Representation: radial levels r_i = r0 + i dr, each an angular grid in (latitude,
// longitude) holding the non-central acceleration a - (-mu r / |r|^3) in the body-fixed
// frame. Stored as float: the non-central part is < 1e-5 km/s^2, so float's 6e-8 relative
// rounding stays < 1e-12 km/s^2 (1e-9 m/s^2 / 1000). Evaluation: on each of the kStencil
// levels around r, degree-7 Lagrange interpolation over that level's kStencil x kStencil
// nodes around (lat, lon); then the same in r across the levels; plus the central term,
// computed exactly.
//
// Each level has its own angular spacing: the field's short wavelengths decay like
// (R/r)^(n+2), so higher levels can be coarser at the same error, and because the radial
// interpolation combines values already interpolated on each level, levels of different
// spacing mix freely (no ghost layers between resolution bands).
//
// Why (lat, lon) grids rather than cubed-sphere cells: the interpolated quantity is a
// Cartesian vector, a smooth function of the point, so f(lat, lon) extends analytically
// across a pole as f(180 deg - lat, lon + 180 deg). Ghost rows beyond each pole are simply
// evaluated at those physical points and no cell is singular. Latitude nodes sit at cell
// centres (none on a pole); longitude wraps through ghost columns, so no modulo in the loop.
//
// Outside [r_lo, r_hi) the exact kernel is used: a trajectory that leaves the shell stays
// exact, only slower.
#include <Eigen/Dense>

#include <cstddef>
#include <memory>
#include <string>
#include <atomic>
#include <functional>
#include <stdexcept>
#include <vector>

#include "models/spherical_harmonic_gravity.hpp"

namespace perilune::models {

struct SurrogateSpec {
  double r_lo_km = 0.0, r_hi_km = 0.0;  // radii the surrogate answers for, [lo, hi)
  double dr_km = 0.0;                   // radial level spacing
  std::vector<int> lat_cells;           // per level (ghosts included): 180 deg / spacing
  // A description that identifies the spec exactly (part of the cache key).
  std::string describe() const;
  int levels() const { return static_cast<int>(lat_cells.size()); }
  double r0_km() const;  // radius of level 0
};

// The levels for altitudes [alt_lo, alt_hi] km above the field's radius R at the angular
// spacing measured (bench/surrogate_bench.cpp) to keep the worst interpolation error below
// 1e-9 m/s^2 at LP165P degree 165: 847 cells (0.21 deg) at 45 km, scaled with altitude like
// the decay of the degree-165 terms. The same spacing serves every lower degree.
SurrogateSpec default_surrogate_spec(double radius_km, double alt_lo_km, double alt_hi_km,
                                     int degree);
// One spacing at every level (for measuring the spacing a field needs, and for tests).
SurrogateSpec uniform_surrogate_spec(double radius_km, double alt_lo_km, double alt_hi_km, double dr_km,
                                     int lat_cells);

// What a long surrogate build reports to and is stopped by: progress(rows done, rows total)
// from any thread (several at once), and a flag that abandons the build (SurrogateBuildCancelled).
struct SurrogateBuildMonitor {
  std::function<void(std::size_t, std::size_t)> progress;
  const std::atomic<bool>* cancel = nullptr;
};
struct SurrogateBuildCancelled : std::runtime_error {
  SurrogateBuildCancelled() : std::runtime_error("gravity surrogate build interrupted") {}
};

class GravitySurrogate {
 public:
  static constexpr int kStencil = 8;  // nodes per axis: degree-7 Lagrange interpolation
  static constexpr int kHalf = kStencil / 2;

  struct Level {
    int nlat = 0, nlon = 0;  // nodes, ghosts included
    double h = 0.0;          // angular spacing, rad
    double inv_h = 0.0;      // 1 / h (the hot loop multiplies, divisions cost ~20 cycles)
    std::size_t offset = 0;  // first float of this level in values()
  };

  // Builds every node with the exact kernel, in parallel (TBB), one latitude row per task.
  GravitySurrogate(const SphericalHarmonicGravity& exact, const SurrogateSpec& spec, const SurrogateBuildMonitor& monitor = {});
  // Adopts node values read from a cache file (io/surrogate_cache.hpp); the size is checked.
  GravitySurrogate(const SphericalHarmonicGravity& exact, const SurrogateSpec& spec,
                   std::vector<float> values);

  // Same contract as SphericalHarmonicGravity::acceleration (km, km/s^2, body-fixed); ws
  // is used only when r lies outside the shell.
  Eigen::Vector3d acceleration(const Eigen::Vector3d& r,
                               SphericalHarmonicGravity::Workspace& ws) const;
  bool covers(double r_km) const { return r_km >= spec_.r_lo_km && r_km < spec_.r_hi_km; }
  // Where a caller's last evaluations were: radius (km), latitude and longitude (rad); for the
  // overload below, one per trajectory.
  struct Coordinates {
    double rho = 0.0, lat = 0.0, lon = 0.0;  // lon in [0, 2 pi)
  };
  struct Track {
    int points = 0;     // evaluations held (0-2)
    Coordinates c[2];   // latest first
  };
  // acceleration(r, ws), then the loads of the rows of the caller's next evaluation started, at
  // the point extrapolated from this one and the two before in `track`, coordinate by
  // coordinate: x_k+1 = 3 (x_k - x_k-1) + x_k-2 (exact for evenly spaced evaluations of a path
  // with constant third derivative; along a lunar orbit at 20 s a few metres off, against ~7 km
  // between nodes), so that they arrive while the caller does other work. For a fixed-step
  // method, one evaluation a step, evenly spaced; the rows, from memory, were about half of a
  // lookup's time. The value returned is acceleration(r, ws)'s to the bit: the prefetch is a
  // hint, wherever the next evaluation really is.
  Eigen::Vector3d acceleration(const Eigen::Vector3d& r, SphericalHarmonicGravity::Workspace& ws, Track& track) const;

  const SurrogateSpec& spec() const { return spec_; }
  const std::vector<Level>& levels() const { return levels_; }
  const float* values() const { return values_.get(); }
  std::size_t value_count() const { return value_count_; }
  const SphericalHarmonicGravity& exact() const { return exact_; }
  std::size_t bytes() const { return value_count_ * sizeof(float); }
  double build_seconds = 0.0;  // wall time of the build (0 when loaded)

  // The levels of a spec and the number of floats they hold (no allocation, no build).
  static std::vector<Level> layout(const SurrogateSpec& spec, std::size_t& value_count);

  // Largest |a_surrogate - a_exact| (km/s^2) over `points` points drawn uniformly in
  // direction and radius within the shell (deterministic for a seed), in parallel.
  double max_error(std::size_t points, unsigned long long seed) const;

 private:
  struct FreeValues {
    void operator()(float* p) const;
  };
  void lay_out();
  static Coordinates coordinates_of(const Eigen::Vector3d& r, double rho);
  Eigen::Vector3d interpolate(const Eigen::Vector3d& r, const Coordinates& c) const;
  void prefetch(const Coordinates& c) const;
  // First float of the stencil whose node below the point is (il, io) on level l: its kStencil
  // rows start here, nlon * 3 floats apart.
  const float* stencil_rows(const Level& l, int il, int io) const;

  const SphericalHarmonicGravity& exact_;
  SurrogateSpec spec_;
  std::vector<Level> levels_;
  double r0_ = 0.0, inv_dr_ = 0.0;
  std::unique_ptr<float[], FreeValues> values_;
  std::size_t value_count_ = 0;
};

}  // namespace perilune::models
