#!/usr/bin/env python3
"""[dispersion] stop through the CLI and the results file, on kind "analytic":
- each grid point's flown rows equal the first n rows of the same campaign flown without stop
  (sample k is the same sample), its other rows are skipped (stop_event precision_reached), none
  pending, and `perilune summary` exits 0 and prints the stop lines;
- /statistics/stop_* hold the samples flown and the interval reached, within the target;
- 1 and 2 threads, two shards merged, mpirun -n 3 (when installed) and --resume after kill -9
  give the same file as one uninterrupted run;
- refusals: an unknown event (naming the valid ones), stop without a dispersion.
Run: ctest -R precision_stop (pytest, PERILUNE_BINARY set)"""
import os
import signal
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from results_digest import differing  # noqa: E402

from checks import check, finish, mpirun, perilune_binary  # noqa: E402

binary = perilune_binary()


CAMPAIGN = """[campaign]
name = "stop"
kind = "analytic"
seed = 11
[function]
name = "linear"
[grid]
"function.beta" = [{betas}]
[dispersion]
samples_per_point = {n}
{stop}
"function.u1" = {{ normal = 1.0 }}
"function.u2" = {{ normal = 1.0 }}
[events]
deep = "g < -0.5"
"""


def write(path, **kw):
    with open(path, "w") as fh:
        fh.write(CAMPAIGN.format(**kw))
    return path


def run(args, **kw):
    return subprocess.run([binary] + args, capture_output=True, text=True, **kw)


def test_precision_stop():
    with tempfile.TemporaryDirectory() as tmp:
        stop = 'stop = { event = "failure", half_width = 0.01, block = 200 }'
        stopped = write(os.path.join(tmp, "stopped.toml"), betas="1.0, 2.0", n=20000, stop=stop)
        fixed = write(os.path.join(tmp, "fixed.toml"), betas="1.0, 2.0", n=20000, stop="")
        s1, s2, fx = (os.path.join(tmp, n) for n in ("s1.h5", "s2.h5", "fixed.h5"))
        r = [run(["run", stopped, "--out", s1, "--threads", "1", "--progress", "none"]),
             run(["run", stopped, "--out", s2, "--threads", "2", "--progress", "none"]),
             run(["run", fixed, "--out", fx, "--progress", "none"])]
        check(all(x.returncode == 0 for x in r), "runs exit 0 " + " ".join(x.stderr[-200:] for x in r if x.returncode))
        bad, n = differing(s1, s2)
        check(not bad, "1 and 2 threads identical (%s of %d datasets)" % (bad or "none", n))
        with h5py.File(s1, "r") as f, h5py.File(fx, "r") as g:
            st, N = f["results/status"][...], 20000
            used = f["statistics/stop_samples"][...]
            for p in range(2):
                k = int(used[p])
                rows = slice(p * N, p * N + k)
                same = np.array_equal(f["results/g"][rows], g["results/g"][rows]) and np.array_equal(st[rows], g["results/status"][rows]) \
                    and np.array_equal(f["inputs/function_u1"][rows], g["inputs/function_u1"][rows])
                check(same and k % 200 == 0 and k < N, "grid point %d: its %d rows equal the fixed run's first %d" % (p, k, k))
                rest = st[p * N + k:(p + 1) * N]
                ev = f["results/stop_event"][p * N + k:(p + 1) * N]
                check(np.all(rest == 4) and all(e in (b"precision_reached", "precision_reached") for e in ev[:5]),
                      "grid point %d: the other %d rows are skipped, precision_reached" % (p, len(rest)))
            hw = f["statistics/stop_half_width"][...]
            check(np.all(hw <= 0.01) and np.all(f["statistics/stop_met"][...] == 1), "half-widths reached %s <= 0.01, met" % hw)
            lo, hi, est = f["statistics/stop_low"][...], f["statistics/stop_high"][...], f["statistics/stop_estimate"][...]
            check(np.allclose(est, f["statistics/failure"][...]) and np.all(lo <= est) and np.all(est <= hi), "stop interval brackets the estimate")
            check(not np.any(st == 0), "no pending rows")
        s = run(["summary", s1])
        check(s.returncode == 0 and "stopped at a precision (failure: 95% half-width <= 0.01" in s.stdout and "(met)" in s.stdout,
              "summary exits 0 and prints the stop lines")

        # Two shards (grid points split between them), merged.
        a, b, m = (os.path.join(tmp, n) for n in ("a.h5", "b.h5", "merged.h5"))
        r = [run(["run", stopped, "--out", a, "--shard", "1/2", "--progress", "none"]),
             run(["run", stopped, "--out", b, "--shard", "2/2", "--progress", "none"])]
        mr = run(["merge", m, a, b])
        check(all(x.returncode == 0 for x in r) and mr.returncode == 0, "shards and merge exit 0 " + (mr.stderr[-200:] if mr.returncode else ""))
        bad, _ = differing(m, s1)
        check(not bad, "two shards merged equal one run (%s)" % (bad or "every dataset"))

        mp = os.path.join(tmp, "mpi.h5")
        r = mpirun(binary, ["run", stopped, "--out", mp, "--threads", "1", "--progress", "none"])
        if r is not None:
            bad, _ = differing(mp, s1)
            check(r.returncode == 0 and not bad, "mpirun -n 3 equals one run (%s)" % (bad or "every dataset"))

        # kill -9 part-way through a longer stopped run, then --resume.
        big = write(os.path.join(tmp, "big.toml"), betas="0.0", n=600000, stop='stop = { event = "failure", half_width = 0.002, block = 4000 }')
        whole, killed = os.path.join(tmp, "whole.h5"), os.path.join(tmp, "killed.h5")
        t0 = time.time()
        r = run(["run", big, "--out", whole, "--progress", "none"])
        took = time.time() - t0
        proc = subprocess.Popen([binary, "run", big, "--out", killed, "--progress", "none"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(max(0.3, 0.4 * took))
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        r2 = run(["run", big, "--out", killed, "--resume", "--progress", "none"])
        reused = [l for l in r2.stderr.splitlines() if l.startswith("resume:")]
        bad, _ = differing(killed, whole)
        check(r.returncode == 0 and r2.returncode == 0 and not bad,
              "kill -9 after %.1f s of a %.1f s run, --resume: identical (%s; %s)" % (max(0.3, 0.4 * took), took, bad or "every dataset",
                                                                                   reused[0] if reused else "?"))

        # Refusals.
        bad_event = write(os.path.join(tmp, "bad.toml"), betas="1.0", n=1000, stop='stop = { event = "early", half_width = 0.01 }')
        r = run(["validate", bad_event])
        check(r.returncode == 2 and "dispersion.stop.event" in r.stderr and "'deep'" in r.stderr and "'failure'" in r.stderr,
              "unknown event refused naming the valid ones: " + r.stderr.strip()[:200])
        no_disp = os.path.join(tmp, "nodisp.toml")
        with open(no_disp, "w") as fh:
            fh.write('[campaign]\nkind = "analytic"\n[dispersion]\nstop = { event = "failure", half_width = 0.01 }\n')
        r = run(["validate", no_disp])
        check(r.returncode == 2 and "dispersion.stop" in r.stderr, "stop without dispersed keys refused: " + r.stderr.strip()[:200])

    finish()
