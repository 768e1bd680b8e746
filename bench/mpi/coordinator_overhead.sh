#!/usr/bin/env bash
# The MPI coordinator's cost per sample and the bytes a sample sends, against the same campaign
# threaded: bench/mpi/trivial-20000.toml (20,000 trivial samples) run 3 times each way,
# alternating, with `mpirun --oversubscribe -n RANKS` (default 3: rank 0 + 2 workers) and
# --threads 1 per worker. Prints each run's wall time and rank 0's "mpi:" line (messages,
# bytes per sample, coordinator busy time per sample; it is on the summary's stream, stdout).
# Usage: bench/mpi/coordinator_overhead.sh [PERILUNE_BINARY] [RANKS]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bin=${1:-$here/../../build/bin/perilune}; ranks=${2:-3}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
for rep in 1 2 3; do
  s=$(date +%s.%N)
  "$bin" run "$here/trivial-20000.toml" --out "$dir/t.h5" --overwrite --threads $((ranks - 1)) --progress none > /dev/null 2>&1
  e=$(date +%s.%N)
  echo "threaded ($((ranks - 1)) threads): $(echo "$e - $s" | bc) s wall"
  s=$(date +%s.%N)
  mpirun --oversubscribe -n "$ranks" "$bin" run "$here/trivial-20000.toml" --out "$dir/m.h5" --overwrite --threads 1 \
    --progress none > "$dir/m.log" 2>&1
  e=$(date +%s.%N)
  echo "mpirun -n $ranks: $(echo "$e - $s" | bc) s wall; $(grep '^mpi:' "$dir/m.log")"
done
