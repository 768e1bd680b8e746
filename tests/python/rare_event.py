#!/usr/bin/env python3
"""[rare_event] through the CLI and the results file, on kind "analytic" (exact answers):
- the linear limit state (n = 2, beta = 4): /rare_event holds probability and cov, the levels and
  every sample flown; the product of the level probabilities is the estimate; the last level's
  failure fraction is recomputed from the stored samples by replaying the chains (seeds from the
  level before, a rejected or unflown step repeats the state); every stored input value is
  F^-1(Phi(z)) of its stored z; the summary prints the estimate, its interval and the
  brute-force count;
- 1 and 2 threads, and mpirun -n 3 when Open MPI is installed, give the same file (every dataset);
- --resume after the group was cut back to its first levels (what a killed run leaves) flies only
  the rest and ends with the uninterrupted file;
- a grid of replicates gives one estimate per grid point;
- refusals: samples_per_point differing from samples_per_level (naming both keys), --shard, a
  metric that is not a column.
Run: ctest -R rare_event (pytest, PERILUNE_BINARY set)"""
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np
from scipy import stats

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from results_digest import differing  # noqa: E402

from checks import check, finish, mpirun, perilune_binary  # noqa: E402

binary = perilune_binary()


CAMPAIGN = """[campaign]
name = "rare"
kind = "analytic"
seed = 3
[function]
name = "linear"
beta = 4.0
dimension = 2
[dispersion]
"function.u1" = {{ normal = 1.0 }}
"function.u2" = {{ normal = 1.0 }}
{grid}
[rare_event]
metric = "g"
below = 0.0
samples_per_level = 500
level_probability = 0.1
"""


def run(args, **kw):
    return subprocess.run([binary] + args, capture_output=True, text=True, **kw)


def replay_last_level(g):
    """The last level's failure fraction from the stored samples alone."""
    level = g["level"][...]
    chain, step, acc, metric = g["chain"][...], g["step"][...], g["accepted"][...], g["g"][...]
    last = int(level.max())
    n = int(g.attrs["samples_per_level"])
    nc = int(round(n * g.attrs["level_probability"]))
    ns = n // nc
    # States of level last-1 (replayed the same way), then its nc smallest are the seeds.
    def states(lv):
        if lv == 0:
            return list(metric[level == 0])
        prev = states(lv - 1)
        seeds = sorted(range(len(prev)), key=lambda k: (prev[k], k))[:nc]
        out = []
        rows = {(int(c), int(s)): (bool(a), m) for c, s, a, m in zip(chain[level == lv], step[level == lv], acc[level == lv], metric[level == lv])}
        for j in range(nc):
            cur = prev[seeds[j]]
            out.append(cur)
            for s in range(1, ns):
                if (j, s) in rows and rows[(j, s)][0]:
                    cur = rows[(j, s)][1]
                out.append(cur)
        return out
    final = states(last)
    return sum(1 for m in final if m < 0.0) / len(final)


def test_rare_event():
    with tempfile.TemporaryDirectory() as tmp:
        toml = os.path.join(tmp, "rare.toml")
        with open(toml, "w") as fh:
            fh.write(CAMPAIGN.format(grid=""))
        one, two = os.path.join(tmp, "one.h5"), os.path.join(tmp, "two.h5")
        r1 = run(["run", toml, "--out", one, "--threads", "1", "--progress", "none"])
        r2 = run(["run", toml, "--out", two, "--threads", "2", "--progress", "none"])
        check(r1.returncode == 0 and r2.returncode == 0, "both runs exit 0 (%d, %d) %s" % (r1.returncode, r2.returncode, r1.stderr[-300:] if r1.returncode else ""))
        bad, n = differing(one, two)
        check(not bad, "1 and 2 threads: identical (%s of %d datasets)" % (bad or "none", n))
        with h5py.File(one, "r") as f:
            g = f["rare_event"]
            P, cov = float(g.attrs["probability"]), float(g.attrs["cov"])
            exact = stats.norm.sf(4.0)
            check(np.isclose(np.prod(g["level_probability"][...]), P, rtol=1e-12), "estimate = product of level probabilities (%.3e)" % P)
            check(abs(np.log(P / exact)) < 3 * np.sqrt(np.log(1 + cov**2)), "estimate %.3e within 3 lognormal sd of Phi(-4) = %.3e (cov %.2f)" % (P, exact, cov))
            frac = replay_last_level(g)
            check(np.isclose(frac, g["level_probability"][-1]), "last level's failure fraction replayed from the stored samples: %.3f" % frac)
            z, u = g["z_function_u1"][...], g["function_u1"][...]
            check(np.allclose(u, stats.norm.ppf(stats.norm.cdf(z)), atol=1e-9), "stored inputs are F^-1(Phi(z))")
            lv0 = g["level"][...] == 0
            check(np.array_equal(g["g"][lv0], f["results/g"][...]), "level 0 is the campaign's /results rows")
            check(int(g["samples_flown"][0]) == len(g["level"]), "samples_flown counts every stored sample")
            check(g.attrs["complete"] == 1 and g.attrs["converged"] == 1, "complete and converged")
        s = run(["summary", one])
        check(s.returncode == 0 and "rare event P(g < 0) by subset simulation" in s.stdout and "plain Monte Carlo needs" in s.stdout,
              "summary prints the estimate and the brute-force count")

        # --resume after the group was cut back to levels 0-1 (what a run killed in level 2 leaves).
        cut = os.path.join(tmp, "cut.h5")
        shutil.copy(one, cut)
        with h5py.File(cut, "r+") as f:
            g = f["rare_event"]
            keep = g["level"][...] <= 1
            cols = {k: g[k][...][keep] for k in g if g[k].shape == g["level"].shape and k != "sample_flown"}
            attrs = dict(g.attrs)
            del f["rare_event"]
            h = f.create_group("rare_event")
            for k, v in attrs.items():
                h.attrs[k] = v
            h.attrs["complete"] = 0.0
            for k, v in cols.items():
                h[k] = v
        r = run(["run", toml, "--out", cut, "--resume", "--progress", "none"])
        flown = [l for l in r.stdout.splitlines() if "rare-event samples" in l]
        check(r.returncode == 0, "resume exits 0 " + (r.stderr[-300:] if r.returncode else ""))
        check(bool(flown) and " 0 rare-event samples" not in flown[0], "resume flies the missing levels: " + (flown[0] if flown else "?"))
        bad, _ = differing(cut, one)
        check(not bad, "resumed file equals the uninterrupted one (%s)" % (bad or "every dataset"))

        # MPI, when installed: rank 0 and two workers.
        m = os.path.join(tmp, "mpi.h5")
        r = mpirun(binary, ["run", toml, "--out", m, "--threads", "1", "--progress", "none"])
        if r is not None:
            bad, _ = differing(m, one)
            check(r.returncode == 0 and not bad, "mpirun -n 3 equals the threaded file (%s) %s" % (bad or "every dataset", r.stderr[-300:] if r.returncode else ""))

        # A grid of replicates: one estimate per grid point.
        grid = os.path.join(tmp, "grid.toml")
        with open(grid, "w") as fh:
            fh.write(CAMPAIGN.format(grid="[grid]\n\"function.replicate\" = [0, 1, 2]"))
        gout = os.path.join(tmp, "grid.h5")
        r = run(["run", grid, "--out", gout, "--progress", "none"])
        with h5py.File(gout, "r") as f:
            p = f["rare_event/probability"][...]
            check(r.returncode == 0 and p.shape == (3,) and len(set(p)) == 3 and np.all(p > 0), "three replicates, three estimates: %s" % p)
            check(f["rare_event/probability"].dims[0][0].name.endswith("grid_point_index"), "per-grid-point datasets over grid_point_index")

        # Refusals.
        bad_spp = os.path.join(tmp, "spp.toml")
        with open(bad_spp, "w") as fh:
            fh.write(CAMPAIGN.format(grid="").replace("[dispersion]\n", "[dispersion]\nsamples_per_point = 100\n"))
        r = run(["validate", bad_spp])
        check(r.returncode == 2 and "dispersion.samples_per_point" in r.stderr and "rare_event.samples_per_level" in r.stderr,
              "samples_per_point != samples_per_level refused naming both: " + r.stderr.strip()[:200])
        r = run(["run", toml, "--out", os.path.join(tmp, "s.h5"), "--shard", "1/2"])
        check(r.returncode == 2 and "cannot be sharded" in r.stderr, "--shard refused: " + r.stderr.strip()[:200])
        bad_metric = os.path.join(tmp, "metric.toml")
        with open(bad_metric, "w") as fh:
            fh.write(CAMPAIGN.format(grid="").replace('metric = "g"', 'metric = "lifetime_days"'))
        r = run(["validate", bad_metric])
        check(r.returncode == 2 and "rare_event.metric" in r.stderr, "unknown metric refused: " + r.stderr.strip()[:200])

    finish()
