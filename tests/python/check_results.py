"""Runs a two-sample campaign, then reads its file with h5py, pandas (via h5py) and xarray (h5netcdf)
and checks the results-file contract (docs/reference/results-file.md).
Run: ctest -R python_reads_results (pytest, PERILUNE_BINARY set)"""
import os
import subprocess
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import perilune_binary  # noqa: E402

CAMPAIGN = """[campaign]
name = "python-check"
max_days = 0.5
[orbit]
a_km = 1788.0
e = 0.001
raan_deg = 240.0
[gravity]
degree = 8
[control]
law = "liu2022"
[grid]
"orbit.i_deg" = [3.0, 27.0]
[output]
trajectory_step_min = 30.0
trajectory = ["altitude_km", "a_km", "e", "i_deg", "mass_kg", "thrusting"]
"""


def test_results_file_contract(tmp_path):
    toml = tmp_path / "c.toml"
    toml.write_text(CAMPAIGN)
    path = str(tmp_path / "c.h5")
    subprocess.run([perilune_binary(), "run", str(toml), "--out", path, "--progress", "none"], check=True, stdout=subprocess.DEVNULL)
    with h5py.File(path, "r", swmr=True) as f:
        assert f.attrs["format"] == "perilune-campaign", f.attrs["format"]
        assert int(f.attrs["format_version"]) == 2
        assert f.attrs["kind"] == "lunar", f.attrs["kind"]
        n = int(f.attrs["n_samples"])
        for key in ("software_version", "created_utc", "campaign_name", "campaign_toml", "campaign_sha256",
                    "seed", "gravity_model", "gravity_degree", "gravity_sha256"):
            assert key in f.attrs, key
        status = f["results/status"][...]
        assert status.shape == (n,)
        assert h5py.check_enum_dtype(f["results/status"].dtype) == {
            "pending": 0, "impact": 1, "max_duration": 2, "failed": 3}
        assert (status != 0).all(), "rows still pending after the run"
        for name in ("lifetime_days", "fuel_depleted_days", "maintenance_days", "fuel_used_kg",
                     "thrust_time_days", "burn_count", "min_altitude_km", "max_altitude_km",
                     "n_steps", "n_force_evals", "wall_seconds", "message", "altitude_fraction",
                     "control_weights", "stop_event"):
            assert name in f["results"], name
            assert f["results"][name].shape[0] == n
        assert f["results/lifetime_days"].attrs["units"] == "day"
        assert "description" in f["results/lifetime_days"].attrs
        events = {e.decode() for e in f["results/stop_event"][...]}
        assert events <= {"impact", "max_days", "failed", "error"} and events, events
        assert np.isinf(f["results/altitude_fraction"].attrs["bin_edges_km"][[0, -1]]).all()
        assert "orbit_i_deg" in f["inputs"] and f["inputs/orbit_i_deg"].attrs["units"] == "degree"
        t = f["trajectories/time_days"][...]
        alt = f["trajectories/altitude_km"][...]
        assert alt.shape == (n, t.size) and alt.dtype == np.float32
        assert np.isfinite(alt[0, 0]) and 10.0 < alt[0, 0] < 100.0
        # pandas through h5py: one row per sample
        import pandas as pd
        df = pd.DataFrame({k: f["results"][k][...] for k in ("lifetime_days", "n_steps", "min_altitude_km")})
        assert len(df) == n

    import xarray as xr
    ds = xr.open_dataset(path, group="results", engine="h5netcdf", phony_dims="access")
    assert "sample" in ds.dims and ds.sizes["sample"] == n, ds
    assert float(ds["lifetime_days"][0]) > 0
    tr = xr.open_dataset(path, group="trajectories", engine="h5netcdf", phony_dims="access")
    assert tr["altitude_km"].dims == ("sample", "time_days"), tr["altitude_km"].dims
    print("results file OK:", n, "samples")
