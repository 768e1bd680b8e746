#!/usr/bin/env python3
"""`perilune validate`'s cost estimate against the measured cost: for every quick preset and
for the trial campaigns (a dispersed 30 km polar orbit, LP165P at degree 8, 20 and 165, with
and without the gravity surrogate, each integrator method; 8 samples of 20 days, 4 of 10 at degree 165),
the estimated core-seconds and the
sum of the flown samples' wall_seconds; each ratio estimate / measured must lie in [0.5, 2].
Prints the table. Samples fly on one thread, so the sum is the core-seconds a run spends; each
campaign flies twice and the smaller sum counts.
Run: ctest -R cost_estimate (pytest, PERILUNE_BINARY set), or by hand for the table alone:
  cost_estimate.py PERILUNE_BINARY [--only SUBSTRING] [--no-check] [--keep DIR]"""
import os
import re
import subprocess
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import perilune_binary  # noqa: E402

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
binary = None  # the perilune executable: set by test_cost_estimate or the command line

TRIAL = """[campaign]
name = "{name}"
max_days = {days}
seed = 39

[epoch]
leap_seconds = "hold"

[orbit]
a_km = 1768.0
e = 0.001
i_deg = 90.0

[gravity]
model = "LP165P"
degree = {degree}
{surrogate}
[integrator]
method = "{method}"
step_s = {step}

[control]
law = "none"

[output]
trajectory_step_min = 0.0

[dispersion]
samples_per_point = {samples}
"orbit.a_km" = {{ normal = 0.5 }}
"orbit.i_deg" = {{ normal = 0.5 }}
"orbit.raan_deg" = {{ uniform = [0.0, 360.0] }}
"""


def trial_campaigns(tmp):
    out = []
    for degree in (8, 20, 165):
        for method, step in (("rkf78", 12.0), ("stormer", 12.0), ("stormer_thrust", 20.0)):
            for surrogate in ("none", "grid"):
                name = f"trial-d{degree}-{method}-{surrogate}"
                # Sums of about a second at least: shorter ones are timing noise.
                text = TRIAL.format(name=name, days=10.0 if degree == 165 else 20.0, samples=4 if degree == 165 else 8,
                                    degree=degree, method=method, step=step,
                                    surrogate=f'surrogate = "grid"\nsurrogate_altitude_km = [20.0, 45.0]\nsurrogate_cache = "{tmp}/cache"\n'
                                    if surrogate == "grid" else "")
                path = os.path.join(tmp, name + ".toml")
                with open(path, "w") as fh:
                    fh.write(text)
                out.append(path)
    return out


def estimate(path):
    text = subprocess.run([binary, "validate", path, "--threads", "1"], check=True, capture_output=True, text=True).stdout
    m = re.search(r"estimated cost: ([0-9.]+) core-seconds", text)
    assert m, text
    return float(m.group(1))


def measured(path, out):
    """The smaller core-second sum of two runs: a run slowed by the machine's other work (seen: the
    same flights 1.9x slower once in a clean-clone CI run) measures the machine, not the campaign."""
    sums = []
    for _ in range(2):
        subprocess.run([binary, "run", path, "--out", out, "--overwrite", "--threads", "1", "--progress", "none"],
                       check=False, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        with h5py.File(out, "r") as f:
            sums.append(float(np.nansum(f["results/wall_seconds"][...])))
    return min(sums)


def outside_bounds(only="", keep=None):
    """Prints the table; returns the campaigns whose ratio lies outside [0.5, 2]."""
    failures = []
    with tempfile.TemporaryDirectory() as tmp_dir:
        tmp = keep or tmp_dir
        os.makedirs(tmp, exist_ok=True)
        # Not the rare-event presets: how many levels they fly depends on the answer (validate
        # assumes three), and they cost minutes on one thread.
        presets = sorted(os.path.join(root, "campaigns", "presets", p) for p in os.listdir(os.path.join(root, "campaigns", "presets"))
                         if (p.endswith("-quick.toml") or p == "quickstart.toml") and not p.startswith("rare-event"))
        print(f"{'campaign':52s} {'estimate':>9s} {'measured':>9s} {'ratio':>6s}")
        for path in presets + trial_campaigns(tmp):
            name = os.path.basename(path)[:-len(".toml")]
            if only and only not in name:
                continue
            e = estimate(path)
            m = measured(path, os.path.join(tmp, name + ".h5"))
            ratio = e / m if m > 0 else float("inf")
            ok = 0.5 <= ratio <= 2.0
            print(f"{name:52s} {e:9.2f} {m:9.2f} {ratio:6.2f}{'' if ok else '  OUTSIDE [0.5, 2]'}", flush=True)
            if not ok:
                failures.append(name)
    return failures


def test_cost_estimate():
    global binary
    binary = perilune_binary()
    failures = outside_bounds()
    assert not failures, "estimate / measured outside [0.5, 2]: " + ", ".join(failures)


if __name__ == "__main__":
    argv = sys.argv
    binary = argv[1]
    failures = outside_bounds(only=argv[argv.index("--only") + 1] if "--only" in argv else "",
                              keep=argv[argv.index("--keep") + 1] if "--keep" in argv else None)
    if failures and "--no-check" not in argv:
        sys.exit("estimate / measured outside [0.5, 2]: " + ", ".join(failures))
