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

- the writer: rank 0 stores every row; each costs --writer-us (measured: the "mpi:" line of
  bench/mpi/coordinator_overhead.sh, "writer ... us per sample"). Rows queue for the single
  writer as they finish, so the job ends when the last row is stored. With the dispatcher and the
  writer on rank 0 one after the other per sample, rank 0 saturates at
  W* = mean sample wall / (overhead + writer) workers: beyond it, more cores do not help.

The measured wall time of every sample is its cost in both schemes, so the comparison is the
scheduling alone. Prints, per W: static and dynamic makespans (dynamic including the writer),
their ratio, the lower bound max(total / W, longest sample, n x rank-0 cost), and the
saturation point W*.

Usage: makespan.py RESULTS.h5 [--workers 4,16,64,256] [--overhead-us 10] [--writer-us 5]
       [--repeat K]   (the campaign's samples K times over, e.g. a 10^6-sample dispersion)"""
import argparse
import heapq
import sys

import h5py
import numpy as np


def writer_makespan(wall, w, dispatch, write):
    """Dynamic batches with the finished rows queued for one writer."""
    free = [(0.0, k) for k in range(w)]
    heapq.heapify(free)
    coordinator = 0.0
    done = []
    for x in wall:
        t, k = heapq.heappop(free)
        coordinator = max(coordinator, t) + dispatch
        heapq.heappush(free, (coordinator + x, k))
        done.append(coordinator + x)
    writer = 0.0
    for t in sorted(done):
        writer = max(writer, t) + write
    return writer


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("file")
    p.add_argument("--workers", default="4,16,64,256")
    p.add_argument("--overhead-us", type=float, default=10.0)
    p.add_argument("--writer-us", type=float, default=0.0)
    p.add_argument("--repeat", type=int, default=1)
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
    wall = np.tile(wall, a.repeat)
    n = wall.size
    rank0 = (a.overhead_us + a.writer_us) * 1e-6
    print(f"{a.file}: {n} samples, wall per sample median {np.median(wall):.3g} s, max {wall.max():.3g} s, "
          f"total {wall.sum():.0f} core-s")
    print(f"rank 0 per sample: dispatch {a.overhead_us:g} us + writer {a.writer_us:g} us; it saturates at "
          f"W* = {wall.mean() / rank0:.0f} workers" if rank0 > 0 else "rank 0 cost not given")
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
        # The writer stores rows in the order they finish, one at a time.
        dynamic = max(t for t, _ in free)
        if a.writer_us > 0:
            dynamic = writer_makespan(wall, w, a.overhead_us * 1e-6, a.writer_us * 1e-6)
        bound = max(wall.sum() / w, wall.max(), n * rank0)
        print(f"| {w} | {static:.3g} | {dynamic:.3g} | {static / dynamic:.2f} | {bound:.3g} |")


if __name__ == "__main__":
    main()
