#!/usr/bin/env python3
"""The Python package perilune and the netCDF view of every results file.

1. Every group of every quick preset's file (and of a tuned campaign, a `perilune frozen`
   table, a cr3bp map with its /periodic_orbits from `perilune run` alone) opens with
   xarray.open_dataset(F, engine="h5netcdf", group=G) and loads, with no custom code.
2. perilune.open_results lays the rows out as the campaign was built, checked against the
   raw rows read with h5py: a grid gets one dimension per grid key with the grid values as
   coordinates (units attached), a grid with dispersions a "replicate" dimension, a dispersed
   campaign "sample"; /statistics means equal the per-sample means they reduce; the campaign
   TOML and hash are attributes; status comes as names.
Run: ctest -R results_package (pytest, PERILUNE_BINARY set)"""
import glob
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np
import xarray as xr

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(root, "python"))
import perilune  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import check, finish, perilune_binary  # noqa: E402

binary = perilune_binary()


def run(args):
    subprocess.run([binary] + args, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def groups_of(path):
    with h5py.File(path, "r") as f:
        out = ["/"]
        f.visititems(lambda n, o: out.append(n) if isinstance(o, h5py.Group) else None)
    return out


def test_results_package():
    with tempfile.TemporaryDirectory() as d:
        files = {}
        presets = sorted(glob.glob(os.path.join(root, "campaigns", "presets", "*quick*.toml")))
        for p in presets:
            name = os.path.basename(p)[:-5]
            files[name] = os.path.join(d, name + ".h5")
            run(["run", p, "--out", files[name], "--progress", "none"])
        tuned = os.path.join(d, "tuned.toml")
        with open(tuned, "w") as fh:
            fh.write('[campaign]\nname = "tuned"\nseed = 3\nmax_days = 3.0\n[orbit]\na_km = 1788.0\ne = 0.0005\n'
                     'i_deg = 27.0\nraan_deg = 240.0\n[gravity]\ndegree = 8\n[control]\nlaw = "liu2022"\n'
                     'weights = "optimize"\n[tuning]\nhorizon_days = 1.5\nbudget = 16\n[output]\ntrajectory_step_min = 0.0\n')
        files["tuned"] = os.path.join(d, "tuned.h5")
        run(["run", tuned, "--out", files["tuned"], "--progress", "none"])
        files["frozen"] = os.path.join(d, "frozen.h5")
        run(["frozen", "--a-km", "1861", "--i-deg", "75:90:1", "--sigma", "0.1736,0.9841", "--out", files["frozen"]])

        # 1. every group through xarray's netCDF reader
        seen = set()
        for name, path in sorted(files.items()):
            for g in groups_of(path):
                try:
                    xr.open_dataset(path, engine="h5netcdf", group=g).load().close()
                    seen.add(g.strip("/").split("/")[0] or "/")
                except Exception as e:  # noqa: BLE001 - any failure is the finding
                    check(False, f"{name}: xarray group {g}: {type(e).__name__}: {e}")
        for g in ("/", "inputs", "results", "statistics", "trajectories", "sensitivity", "maneuvers",
                  "periodic_orbits", "tuning", "frozen", "evector", "coverage"):
            check(g in seen, f"no file had group {g} (the walk must cover it)")
        print(f"xarray opened every group of {len(files)} files ({', '.join(sorted(seen))})")

        # 2. open_results: a grid (Figs. 13-14 quick: i x RAAN x thrust)
        path = files["liu2022-fig13-14-lifetime-maps-quick"]
        ds = perilune.open_results(path)
        check(ds.lifetime_days.dims == ("orbit_i_deg", "orbit_raan_deg", "spacecraft_thrust_mN"),
              f"grid dims {ds.lifetime_days.dims}")
        with h5py.File(path, "r") as f:
            gi = f["inputs/grid_index"][...]
            raw = f["results/lifetime_days"][...]
            toml = f.attrs["campaign_toml"]
            i_in = f["inputs/orbit_i_deg"][...]
        check(all(ds.lifetime_days.values[tuple(gi[k])] == raw[k] for k in range(raw.size)), "grid cells hold their samples")
        check(np.array_equal(ds.orbit_i_deg.values, np.unique(i_in)), f"i coordinate {ds.orbit_i_deg.values}")
        check(ds.orbit_i_deg.attrs.get("units") == "degree", f"i units {ds.orbit_i_deg.attrs}")
        check(ds.attrs["campaign_toml"] == (toml.decode() if isinstance(toml, bytes) else toml), "campaign TOML attribute")
        check(len(ds.attrs["campaign_sha256"]) == 64, "campaign hash attribute")
        check(set(np.unique(ds.status.values)) <= {"impact", "max_duration", "failed"}, f"status names {np.unique(ds.status.values)}")
        check(np.allclose(ds.statistics_lifetime_days.values, ds.lifetime_days.values, equal_nan=True),
              "statistics mean of a one-sample grid point is the sample")
        check(ds.a_km.dims == ("orbit_i_deg", "orbit_raan_deg", "spacecraft_thrust_mN", "time_days"), f"trajectory dims {ds.a_km.dims}")
        print("grid campaign: dims", ds.lifetime_days.dims)

        # a grid with dispersions: (band, replicate); the statistics mean is the mean over replicates
        ds = perilune.open_results(files["song2019-monte-carlo-quick"])
        check(ds.total_delta_v_mps.dims == ("control_band_km", "replicate"), f"dispersed grid dims {ds.total_delta_v_mps.dims}")
        check(ds.sizes["replicate"] == 20, f"replicates {ds.sizes['replicate']}")
        check(np.allclose(ds.statistics_total_delta_v_mps.values, ds.total_delta_v_mps.mean("replicate").values, rtol=1e-12),
              "statistics mean over the replicates")
        check("maneuvers_delta_v_mps" in ds and ds.maneuvers_delta_v_mps.dims == ("maneuvers_row",), "the /maneuvers table")
        # a refined grid: the finest values of each key, the flown samples in their cells (a profile
        # along the refined i at each RAAN), the base grid's statistics aligned onto it
        path = files["refine-quick"]
        ds = perilune.open_results(path)
        check(ds.lifetime_days.dims == ("orbit_i_deg", "orbit_raan_deg"), f"refined dims {ds.lifetime_days.dims}")
        with h5py.File(path, "r") as f:
            st = f["results/status"][...]
            life = f["results/lifetime_days"][...]
            i_in, raan_in = f["inputs/orbit_i_deg"][...], f["inputs/orbit_raan_deg"][...]
        flown = st != 4
        check(ds.sizes["orbit_i_deg"] == np.unique(i_in[flown]).size, f"refined i values {ds.orbit_i_deg.values}")
        check(all(ds.lifetime_days.sel(orbit_i_deg=i_in[k], orbit_raan_deg=raan_in[k]).item() == life[k]
                  for k in np.nonzero(flown)[0]), "refined cells hold their samples")
        check(int(np.isfinite(ds.lifetime_days.values).sum()) == int(flown.sum()), "one cell per flown sample")
        # dispersion only: "sample"
        ds = perilune.open_results(files["lifetime-monte-carlo-quick"])
        check(ds.lifetime_days.dims == ("sample",), f"dispersed dims {ds.lifetime_days.dims}")
        check(ds.sizes["sample"] == 48, "48 samples")
        # cr3bp map from `perilune run` alone: the periodic orbits are variables (grid keys in the
        # file's axis order, /inputs/grid_index attribute axes: sorted by name)
        ds = perilune.open_results(files["deleo2022-map-earth-side-quick"])
        check("periodic_orbits_x0" in ds and ds.sizes.get("periodic_orbits_orbit", 0) > 0, "cr3bp /periodic_orbits from perilune run")
        check(ds.crossing_xdot.dims == ("initial_c0", "initial_x0", "thrust_alpha_deg", "crossing"), f"cr3bp dims {ds.crossing_xdot.dims}")
        # [coverage]: the /coverage arrays laid out like /results, with their own axes
        ds = perilune.open_results(files["deleo2022-constellation-visibility-quick"])
        check(ds.coverage_max_visibility_days.dims == ("coverage_moon_orbit_inclination_deg", "lat_deg", "lon_deg"),
              f"coverage map dims {ds.coverage_max_visibility_days.dims}")
        check(ds.coverage_elevation_deg.dims == ("coverage_moon_orbit_inclination_deg", "station", "satellite", "series_point"),
              f"elevation dims {ds.coverage_elevation_deg.dims}")
        ds = perilune.open_results(files["deleo2022-constellation-dispersed-quick"])
        check("statistics_coverage_continuous_fraction_q95" in ds, "coverage statistics of the dispersed preset")
        # the quick-start and the liu2022 presets state the leap-second assumption; the file records it
        ds = perilune.open_results(files["liu2022-maintained-quick"])
        check(ds.attrs.get("epoch_leap_seconds") == "hold" and float(ds.attrs.get("epoch_tai_minus_utc_s")) == 37.0,
              "the leap-second assumption is in the attributes")

    finish()
