#!/usr/bin/env bash
# MPI campaigns on this machine, oversubscribed (mpirun --oversubscribe -n 3: rank 0 writes, two
# worker ranks fly): the file equals a 1-thread run bit for bit (tests/python/results_digest.py,
# timing columns excluded) for a maintained preset and for a campaign with failing samples; a
# SIGINT to mpirun closes the file with the rest pending and --resume under MPI completes it
# identically (a refined grid too, level by level); after kill -9 of the whole job a threaded --resume completes it identically; a
# worker killed mid-run takes the job down with a non-zero status, no hang, the file resumable;
# a run rank 0 refuses ends every rank with one error.
# Usage: mpi_test.sh PERILUNE_BINARY PYTHON
set -uo pipefail
bin="$1"; py="$2"; here=$(cd "$(dirname "$0")" && pwd); root=$(cd "$here/../.." && pwd)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl_vader_single_copy_mechanism=none
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
mpi=("${MPIEXEC:-mpirun}" --oversubscribe -n 3)
# On any failure every log of the runs so far is printed (each run writes one: $dir/<step>.log).
fail() {
  echo "FAIL: $*"
  for f in "$dir"/*.log "$dir"/*.err; do [ -f "$f" ] && { echo "----- $(basename "$f")"; cat "$f"; }; done
  exit 1
}
same() {  # same FILE_A FILE_B: every dataset's digest equal
  "$py" -c "
import sys; sys.path.insert(0, '$root/tests/python')
from results_digest import differing
bad, n = differing('$1', '$2')
print('$(basename "$1")', n, 'datasets', 'identical' if not bad else 'DIFFERENT: ' + ', '.join(bad))
sys.exit(1 if bad else 0)" || fail "$1 differs from $2"
}
wait_for_rows() {  # wait_for_rows FILE N: until N samples are final in the live file (SWMR read), 60 s at most
  for _ in $(seq 600); do
    n=$("$py" -c "import h5py; f = h5py.File('$1', 'r', swmr=True); print(int((f['results/status'][...] > 0).sum()))" 2> /dev/null) || n=0
    [ "$n" -ge "$2" ] && return 0
    sleep 0.1
  done
  fail "$1: fewer than $2 final rows after 60 s"
}
count_status() {  # count_status FILE STATUS
  "$py" -c "import h5py; print(int((h5py.File('$1', 'r')['results/status'][...] == $2).sum()))"
}

# 1. Equality with the threaded run: a maintained preset (liu2022 law, trajectories, histograms).
preset="$root/campaigns/presets/liu2022-fig13-14-lifetime-maps-quick.toml"
"$bin" run "$preset" --out "$dir/t1.h5" --threads 1 --progress none > "$dir/run01.log" 2>&1 || fail "threaded run"
"${mpi[@]}" "$bin" run "$preset" --out "$dir/m1.h5" --threads 1 --progress none > "$dir/m1.log" 2> "$dir/m1.err" || fail "mpirun run (stderr in m1.err)"
# The coordinator's line, whole and on stdout after the wall time (mpirun forwards stdout and
# stderr through separate pipes; on stderr the line once landed inside stdout's wall-time line).
grep -A1 "^wall time: " "$dir/m1.log" | grep -q "^mpi: 2 worker rank(s); coordinator received" || fail "no coordinator line in m1.log: the run did not go through MPI"
same "$dir/m1.h5" "$dir/t1.h5"

# 1b. A refined grid: the dispatcher serves one run per refinement level; same file as threads.
"$bin" run "$root/campaigns/presets/refine-quick.toml" --out "$dir/t1r.h5" --threads 1 --progress none > "$dir/run02.log" 2>&1 || fail "threaded refined run"
"${mpi[@]}" "$bin" run "$root/campaigns/presets/refine-quick.toml" --out "$dir/m1r.h5" --threads 1 --progress none > "$dir/m1r.log" 2>&1 || fail "mpirun refined run"
same "$dir/m1r.h5" "$dir/t1r.h5"

# 2. A failing sample is recorded as failed, with its reason, and the campaign goes on (exit 3).
"$bin" run "$here/failing-sample.toml" --out "$dir/t2.h5" --threads 1 --progress none > "$dir/run03.log" 2>&1; [ $? -eq 3 ] || fail "threaded failing run should exit 3"
"${mpi[@]}" "$bin" run "$here/failing-sample.toml" --out "$dir/m2.h5" --threads 1 --progress none > "$dir/run04.log" 2>&1
[ "$(count_status "$dir/m2.h5" 3)" -eq 3 ] || fail "expected 3 failed samples under MPI"
[ "$(count_status "$dir/m2.h5" 2)" -eq 3 ] || fail "expected 3 finished samples under MPI"
"$py" -c "import h5py, sys; m = h5py.File('$dir/m2.h5')['results/message'][...]; sys.exit(0 if sum(b'step limit' in x for x in m) == 3 else 1)" || fail "failure reason not recorded"
same "$dir/m2.h5" "$dir/t2.h5"

# 3. SIGINT to mpirun: non-zero status, the file closed with pending samples, --resume under MPI
#    completes it identically.
long="$here/interruptible.toml"
"$bin" run "$long" --out "$dir/t3.h5" --threads 2 --progress none > "$dir/run05.log" 2>&1 || fail "threaded long run"
"${mpi[@]}" "$bin" run "$long" --out "$dir/m3.h5" --threads 1 --progress none > "$dir/m3.log" 2>&1 &
pid=$!; wait_for_rows "$dir/m3.h5" 4; kill -INT $pid; wait $pid; rc=$?
[ $rc -ne 0 ] || fail "an interrupted MPI run exited 0"
pending=$(count_status "$dir/m3.h5" 0) || fail "the interrupted file does not open"
[ "$pending" -gt 0 ] || fail "SIGINT came too late to test (nothing pending)"
"${mpi[@]}" "$bin" run "$long" --out "$dir/m3.h5" --resume --threads 1 --progress none > "$dir/run06.log" 2>&1 || fail "MPI --resume"
same "$dir/m3.h5" "$dir/t3.h5"

# 4. kill -9 of the whole job; a threaded --resume completes the file identically.
"${mpi[@]}" "$bin" run "$long" --out "$dir/m4.h5" --threads 1 --progress none > "$dir/run07.log" 2>&1 &
pid=$!; wait_for_rows "$dir/m4.h5" 4
pkill -9 -f -- "--out $dir/m4.h5"; kill -9 $pid 2> /dev/null; wait $pid 2> /dev/null
"$bin" run "$long" --out "$dir/m4.h5" --resume --threads 2 --progress none > "$dir/r4.log" 2>&1 || fail "threaded --resume after kill -9"
same "$dir/m4.h5" "$dir/t3.h5"

# 5. A worker dies: the job ends non-zero within 30 s (no hang), the file resumable.
"${mpi[@]}" "$bin" run "$long" --out "$dir/m5.h5" --threads 1 --progress none > "$dir/run08.log" 2>&1 &
pid=$!; wait_for_rows "$dir/m5.h5" 4
worker=$(pgrep -f -- "--out $dir/m5.h5" | grep -v "^$pid$" | tail -1)
kill -9 "$worker"
for _ in $(seq 300); do kill -0 $pid 2> /dev/null || break; sleep 0.1; done
kill -0 $pid 2> /dev/null && { kill -9 $pid; fail "the job hung after a worker died"; }
wait $pid; rc=$?
[ $rc -ne 0 ] || fail "the job exited 0 after a worker died"
"$bin" run "$long" --out "$dir/m5.h5" --resume --threads 2 --progress none > "$dir/run09.log" 2>&1 || fail "--resume after a dead worker"
same "$dir/m5.h5" "$dir/t3.h5"
# 6. Rank 0 refuses the run after the workers are up (a resume of another campaign's file): one
#    error, exit status 2, every rank gone within 60 s.
timeout 60 "${mpi[@]}" "$bin" run "$here/failing-sample.toml" --out "$dir/t3.h5" --resume --threads 1 --progress none \
  > /dev/null 2> "$dir/m6.log"; rc=$?
[ $rc -eq 124 ] && fail "a refused MPI run hung"
[ $rc -ne 0 ] || fail "a refused MPI run exited 0"
[ "$(grep -c '^error: cannot resume' "$dir/m6.log")" -eq 1 ] || fail "expected one 'cannot resume' error"
echo "MPI: equality, failing samples, SIGINT + resume, kill -9 + resume, dead worker, refused run: OK"
