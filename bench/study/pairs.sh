# Shared by the A/B benches (method_ratio.sh: a preset against its rkf78 copy; build_ab.sh: two
# builds on one preset). Sourced, not run; the caller sets py (a Python with h5py).

# The core-seconds of a results file: the sum of /results/wall_seconds, 3 decimals.
core_seconds() {
  "$py" -c "import h5py,sys; print(f\"{float(h5py.File(sys.argv[1],'r')['results/wall_seconds'][:].sum()):.3f}\")" "$1"
}

# run_campaign BIN PRESET OUT THREADS LOG: one run into OUT, quiet; on failure the log's tail and exit 1.
run_campaign() {
  "$1" run "$2" --out "$3" --threads "$4" --progress none --overwrite > "$5" 2>&1 \
    || { echo "error: $2 failed with $1:" >&2; tail -5 "$5" >&2; exit 1; }
}

# interleaved_pairs N FIRST SECOND AFTER: N pairs of the commands FIRST and SECOND, FIRST first in
# the odd pairs and SECOND first in the even ones (so a warm-up or a neighbour's burst is not
# always one side's), then AFTER with the pair's number.
interleaved_pairs() {
  local n="$1" first="$2" second="$3" after="$4" p
  for p in $(seq 1 "$n"); do
    if [ $((p % 2)) = 1 ]; then "$first"; "$second"; else "$second"; "$first"; fi
    "$after" "$p"
  done
}

# pair_header LABEL_1 LABEL_2 RATIO: the header of the rows pair_row prints.
pair_header() { printf '%-6s %14s %14s %8s\n' pair "$1" "$2" "$3"; }

# pair_row P FILE_1 FILE_2: one table row (the pair's number, each file's core-seconds, their
# ratio 1 / 2: the second side's speed-up), the ratio also appended to the caller's array `ratios`.
pair_row() {
  local c1 c2 r
  c1=$(core_seconds "$2"); c2=$(core_seconds "$3")
  r=$("$py" -c "print(f'{$c1 / $c2:.3f}')")
  ratios+=("$r")
  printf '%-6s %14s %14s %8s\n' "$1" "$c1" "$c2" "$r"
}
