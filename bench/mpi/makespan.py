#!/usr/bin/env python3
"""Makespan of static shards against dynamic batches for the per-sample wall times a campaign
recorded (/results/wall_seconds), simulated for W workers of one core each.

- static: `--shard K/W`, Perilune's longest-processing-time-first split of the samples by their
  *expected* cost (campaigns/campaign_runner.cpp, shard_samples). For a campaign whose samples
  all have the same expected cost (same max_days, degree and tolerance: the study's maps),
  that split is round-robin in sample order: sample i goes to shard i mod W. The script checks
  that condition and refuses otherwise.
- dynamic: the MPI dispatcher: samples in the same order (longest expected first; all equal
  here, so index order), one at a time to whichever worker is free, each hand-out costing
  --overhead-us of coordinator time (measured: bench/mpi/coordinator_overhead.sh).

The measured wall time of every sample is its cost in both schemes, so the comparison is the
scheduling alone. Prints, per W: static and dynamic makespans, their ratio, and the lower bound
max(total / W, longest sample).

Usage: makespan.py RESULTS.h5 [--workers 4,16,64,256] [--overhead-us 10]"""
import argparse
import heapq
import sys

import h5py
import numpy as np


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("file")
    p.add_argument("--workers", default="4,16,64,256")
    p.add_argument("--overhead-us", type=float, default=10.0)
    a = p.parse_args()
    with h5py.File(a.file, "r") as f:
        wall = f["results/wall_seconds"][...].astype(float)
        status = f["results/status"][...]
        for key in ("campaign_max_days", "gravity_degree", "integrator_tolerance"):
            if key in f["inputs"] and np.ptp(f["inputs"][key][...]) != 0:
                sys.exit(f"{a.file}: /inputs/{key} varies, so the expected costs differ and the static split is not "
                         "round-robin; this simulation covers equal expected costs only")
    if (status == 0).any():
        sys.exit(f"{a.file}: {int((status == 0).sum())} samples pending; simulate a finished campaign")
    n = wall.size
    print(f"{a.file}: {n} samples, wall per sample median {np.median(wall):.2f} s, max {wall.max():.2f} s, "
          f"total {wall.sum():.0f} core-s")
    print("| workers | static shards [s] | dynamic batches [s] | static / dynamic | lower bound [s] |")
    print("|---|---|---|---|---|")
    for w in (int(x) for x in a.workers.split(",")):
        static = max(wall[k::w].sum() for k in range(w))
        free = [(0.0, k) for k in range(w)]
        heapq.heapify(free)
        coordinator = 0.0  # the coordinator hands out one batch at a time
        for x in wall:
            t, k = heapq.heappop(free)
            coordinator = max(coordinator, t) + a.overhead_us * 1e-6
            heapq.heappush(free, (coordinator + x, k))
        dynamic = max(t for t, _ in free)
        bound = max(wall.sum() / w, wall.max())
        print(f"| {w} | {static:.0f} | {dynamic:.0f} | {static / dynamic:.2f} | {bound:.0f} |")


if __name__ == "__main__":
    main()
