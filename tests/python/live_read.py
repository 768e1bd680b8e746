"""While a campaign runs, h5py with swmr=True must see finished rows (status != pending).
Run: ctest -R python_reads_running_campaign (pytest, PERILUNE_BINARY set)"""
import os
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "python"))
import perilune  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import perilune_binary  # noqa: E402

binary = perilune_binary()


def test_live_read():
    with tempfile.TemporaryDirectory() as d:
        # Long enough (30 days x 38 samples, several seconds) that the reader sees the file mid-run:
        # at 6 days the campaign sometimes ended before the first read (seen once on this machine).
        toml = os.path.join(d, "live.toml")
        with open(toml, "w") as f:
            f.write('[campaign]\nname = "live"\nmax_days = 30.0\n[orbit]\na_km = 1788.0\ne = 0.001\nraan_deg = 240.0\n'
                    '[gravity]\ndegree = 30\n[control]\nlaw = "liu2022"\n'
                    '[grid]\n"orbit.i_deg" = { start = 0.0, stop = 90.0, step = 5.0 }\n"spacecraft.thrust_mN" = [10.0, 20.0]\n')
        out = os.path.join(d, "live.h5")
        proc = subprocess.Popen([binary, "run", toml, "--out", out, "--progress", "none"],
                                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        seen, total, deadline = 0, 0, time.time() + 120
        while time.time() < deadline and proc.poll() is None:
            try:
                with h5py.File(out, "r", swmr=True) as f:
                    st = f["results/status"]
                    st.refresh()
                    s = st[...]
                    total = s.size
                    final = s != 0
                    seen = int(final.sum())
                    if 0 < seen < total:
                        life = f["results/lifetime_days"]
                        life.refresh()
                        assert np.isfinite(life[...][final]).all(), "a final row without its data"
                        break
            except (OSError, KeyError):
                pass
            time.sleep(0.1)
        running = proc.poll() is None
        # The package reads the live file too (SWMR, once h5py's handle above is closed): the grid
        # laid out, pending cells named so, the final ones with their values.
        ds = perilune.open_results(out)
        assert ds.lifetime_days.dims == ("orbit_i_deg", "spacecraft_thrust_mN"), ds.lifetime_days.dims
        done = ds.status.values != "pending"
        assert 0 < done.sum() and np.isfinite(ds.lifetime_days.values[done]).all()
        live_done, live_total = int(done.sum()), done.size
        proc.wait()
        assert proc.returncode == 0, proc.returncode
        assert running and 0 < seen < total, f"saw {seen}/{total} final rows while running={running}"
        print(f"live reader saw {seen}/{total} final rows while the campaign ran (perilune.open_results: {live_done}/{live_total})")
