#!/usr/bin/env python3
"""Dispersed inputs as a new user meets them, through the CLI and the results file:
- the trial campaign (a 30 km circular polar orbit, LP165P 20x20, law "none", 60 days, a_km ~
  normal(1768, 40), i ~ normal(90, 0.5), node uniform): `perilune validate` warns with the
  probability of drawing under the surface; every sample drawn under it is failed with a message
  naming the key and the drawn value; every impact row ends at the surface (min_altitude_km >=
  -0.001 km); /statistics holds impacted and its four interval datasets, and `perilune summary`
  prints the impacted line first, with both intervals; with truncated_normal min = 1740 no sample
  fails;
- the Clopper-Pearson and Wilson intervals in /statistics against scipy's beta quantiles and the
  Wilson formula;
- `perilune summary --event EXPR` on the file, and a malformed expression refused;
- each new distribution's draws (10^4, sampler random) against scipy.stats by a Kolmogorov-Smirnov
  test (fixed seed: p > 0.001 is a deterministic check that the law is the one named).
Run: ctest -R dispersed_inputs (pytest, PERILUNE_BINARY set)"""
import os
import re
import subprocess
import sys
import tempfile

import h5py
import numpy as np
from scipy import stats

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import check, finish, perilune_binary  # noqa: E402

binary = perilune_binary()


TRIAL = """[campaign]
name = "trial"
max_days = 60.0
seed = 0
[epoch]
leap_seconds = "hold"
[orbit]
a_km = 1768.0
e = 0.001
i_deg = 90.0
[gravity]
model = "LP165P"
degree = 20
[control]
law = "none"
[output]
trajectory_step_min = 0.0
[dispersion]
samples_per_point = 20
"orbit.a_km" = {a}
"orbit.i_deg" = {{ normal = 0.5 }}
"orbit.raan_deg" = {{ uniform = [0.0, 360.0] }}
"""


def run(tmp, name, text, extra=()):
    path = os.path.join(tmp, name + ".toml")
    with open(path, "w") as fh:
        fh.write(text)
    out = os.path.join(tmp, name + ".h5")
    validate = subprocess.run([binary, "validate", path], capture_output=True, text=True)
    result = subprocess.run([binary, "run", path, "--out", out, "--progress", "none", *extra], capture_output=True, text=True)
    return validate, result, out


def test_dispersed_inputs():
    with tempfile.TemporaryDirectory() as tmp:
        v, r, out = run(tmp, "normal", TRIAL.format(a="{ normal = 40.0 }"))
        check("orbit.a_km ~ normal(1768, 40): P(orbit.a_km <= 1738 km) = 22.7 %" in v.stdout, "validate warns with P = 22.7 %")
        check(r.returncode == 3, f"a campaign with failed samples exits 3 (got {r.returncode})")
        with h5py.File(out, "r") as f:
            status = f["results/status"][...]
            a = f["inputs/orbit_a_km"][...]
            msg = [m.decode() for m in f["results/message"][...]]
            low = f["results/min_altitude_km"][...]
            life = f["results/lifetime_days"][...]
            under = a * (1 - 0.001) <= 1738.0
            check(under.any(), f"the trial draws samples under the surface ({under.sum()} of {len(a)})")
            check(bool((status[under] == 3).all()), "every sample drawn under the surface is failed")
            check(all(f"the dispersion of orbit.a_km drew {a[k]:.4f}"[:40] in msg[k] for k in np.flatnonzero(under)),
                  "their message names the key and the drawn value")
            check(bool(np.isnan(life[under]).all()), "a failed sample has no lifetime")
            impact = status == 1
            check(bool((low[impact] >= -0.001).all()), f"every impact row ends at the surface (lowest {low[impact].min():.4f} km)")
            st = f["statistics"]
            for name in ("impacted", "impacted_wilson_low", "impacted_wilson_high", "impacted_cp_low", "impacted_cp_high"):
                check(name in st, f"/statistics/{name}")
            n_ok = int(((status == 1) | (status == 2)).sum())
            k = int(impact.sum())
            check(abs(st["impacted"][0] - k / n_ok) < 1e-12, f"impacted = {k} of {n_ok} finished samples (failed ones left out)")
            lo, hi = stats.beta.ppf(0.025, k, n_ok - k + 1) if k > 0 else 0.0, stats.beta.ppf(0.975, k + 1, n_ok - k) if k < n_ok else 1.0
            check(abs(st["impacted_cp_low"][0] - lo) < 1e-9 and abs(st["impacted_cp_high"][0] - hi) < 1e-9,
                  f"Clopper-Pearson [{st['impacted_cp_low'][0]:.6f}, {st['impacted_cp_high'][0]:.6f}] equals scipy's beta quantiles")
            z = stats.norm.ppf(0.975)
            p = k / n_ok
            centre = (p + z * z / (2 * n_ok)) / (1 + z * z / n_ok)
            half = z * np.sqrt(p * (1 - p) / n_ok + z * z / (4 * n_ok * n_ok)) / (1 + z * z / n_ok)
            check(abs(st["impacted_wilson_low"][0] - (centre - half)) < 1e-12, "Wilson interval as its formula gives")
            check("maintenance_days" not in f["results"], "an uncontrolled file has no maintenance columns")
            check(f["inputs/orbit_a_km"].attrs["dispersion"] == "{ normal = 40.0 }", "the distribution is recorded as given")
        summary = subprocess.run([binary, "summary", out], capture_output=True, text=True).stdout
        line = re.search(r"impacted by day 60: (\d+) of (\d+) = [0-9.]+ \[[0-9.]+, [0-9.]+\] \(Wilson\), \[[0-9.]+, [0-9.]+\] \(Clopper-Pearson\)",
                         summary)
        check(line is not None, "summary prints the impacted line with both intervals")
        stats_block = summary.split("statistics over", 1)[1] if "statistics over" in summary else ""
        check(stats_block.split("\n")[1].strip().startswith("impacted by day 60"), "the impacted line comes first")
        check("maintenance_days" not in summary, "the summary prints no column that does not apply")
        # Events asked of an existing file.
        asked = subprocess.run([binary, "summary", "--event", "lifetime_days < 30", out], capture_output=True, text=True)
        with h5py.File(out, "r") as f:
            st = f["results/status"][...]
            life = f["results/lifetime_days"][...]
            finished = (st == 1) | (st == 2)
            k30 = int((finished & (life < 30)).sum())
        check(f"lifetime_days < 30: {k30} of {int(finished.sum())} = " in asked.stdout, f"summary --event counts {k30} samples")
        bad = subprocess.run([binary, "summary", "--event", "lifetime_dayz < 30", out], capture_output=True, text=True)
        check(bad.returncode == 2 and bad.stderr.count("error:") == 1 and "position 0" in bad.stderr,
              f"a bad --event is refused with one error naming the position (exit {bad.returncode})")

        v, r, out = run(tmp, "truncated", TRIAL.format(a="{ truncated_normal = { sigma = 40.0, min = 1740.0 } }"))
        check("warning: orbit.a_km" not in v.stdout, "a truncated_normal draws no invalid state: no warning")
        with h5py.File(out, "r") as f:
            check(bool((f["results/status"][...] != 3).all()), "with truncated_normal min = 1740 no sample fails")

        # The laws the new distributions name, against scipy.stats.
        draws = {
            "truncated_normal": ('{ truncated_normal = { sigma = 40.0, min = 1740.0, max = 1900.0 } }',
                                 stats.truncnorm((1740.0 - 1788.0) / 40.0, (1900.0 - 1788.0) / 40.0, loc=1788.0, scale=40.0)),
            "lognormal": ('{ lognormal = { median = 1790.0, sigma_ln = 0.01 } }', stats.lognorm(0.01, scale=1790.0)),
            "rayleigh": ('{ rayleigh = 30.0 }', stats.rayleigh(scale=30.0)),
        }
        for name, (spec, law) in draws.items():
            # Flights of a quarter of an hour: the draws are what is tested (/inputs).
            text = ("[campaign]\nseed = 3\nmax_days = 0.01\n[epoch]\nleap_seconds = \"hold\"\n[gravity]\ndegree = 2\n[output]\ntrajectory_step_min = 0.0\n"
                    f"[dispersion]\nsamples_per_point = 10000\n\"orbit.a_km\" = {spec}\n")
            path = os.path.join(tmp, name + ".toml")
            with open(path, "w") as fh:
                fh.write(text)
            out = os.path.join(tmp, name + ".h5")
            subprocess.run([binary, "run", path, "--out", out, "--progress", "none", "--threads", "2"], capture_output=True)
            with h5py.File(out, "r") as f:
                a = f["inputs/orbit_a_km"][...]
            ks = stats.kstest(a, law.cdf)
            check(ks.pvalue > 0.001, f"{name}: 10^4 draws against scipy.stats (Kolmogorov-Smirnov p = {ks.pvalue:.3f})")

    finish()
