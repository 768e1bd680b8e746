#!/usr/bin/env bash
# Write failures lose nothing computed (issue "reliability round"). Each case runs a quick preset
# into a size-limited tmpfs (disk full: ENOSPC) or under `ulimit -f` (EFBIG), expects exit status
# 4 with the one message (file, OS reason, samples safe, the command to go on), frees the space,
# runs --resume and compares the file with an uninterrupted run (tests/python/results_digest.py,
# timing columns aside). The resume must reuse exactly the rows the message called safe: none of
# them is flown again. Cases:
#   1 disk full mid-run (threads 1: the run that used to end in std::terminate)
#   2 disk full at the first flush (the journal or the file's creation fails)
#   3 file-size limit in the middle of a flush (the HDF5 file is torn: rebuilt from the journal)
#   4 file-size limit when the file is created
#   5 a shard run into a full disk, then resumed, then merged
#   6 a merge into a full disk: its half-written output removed, the shards untouched
#   7 MPI (when mpirun exists): rank 0 writes into a full disk; every rank ends, no hang
#   8 a read-only surrogate cache: one warning, the run goes on
# tmpfs needs root (CI runs as root): without it cases 1, 2, 5-8 are skipped with a message.
# Usage: write_failures.sh PERILUNE_BINARY PYTHON
set -uo pipefail
bin="$1"; py="$2"; here=$(cd "$(dirname "$0")" && pwd); root=$(cd "$here/../.." && pwd)
presets="$root/campaigns/presets"
dir=$(mktemp -d); mnt="$dir/mnt"; mkdir -p "$mnt"
cleanup() { mountpoint -q "$mnt" && umount "$mnt"; rm -rf "$dir"; }
trap cleanup EXIT
fail() { echo "FAIL: $*"; for f in "$dir"/*.log; do [ -f "$f" ] && { echo "--- $f"; cat "$f"; }; done; exit 1; }
same() {  # same FILE_A FILE_B
  "$py" -c "
import sys; sys.path.insert(0, '$root/tests/python')
from results_digest import differing
bad, n = differing('$1', '$2')
print('  ', '$(basename "$1")', n, 'datasets', 'identical' if not bad else 'DIFFERENT: ' + ', '.join(bad))
sys.exit(1 if bad else 0)" || fail "$1 differs from $2"
}
# expect_failure LOG REASON: exit status 4 was seen; the message names the reason and the way on.
expect_failure() {
  grep -q "^error: cannot write .*$2" "$1" || fail "$1: no 'cannot write ... $2' line"
  grep -q "samples are safely stored in\|the shard files are untouched" "$1" || fail "$1: no count of safe samples"
  grep -q "then continue with: .* --resume\|then run the merge again" "$1" || fail "$1: no way on"
  [ "$(grep -c '^error:' "$1")" -eq 1 ] || fail "$1: more than one error line"
  ! grep -q "terminate called" "$1" || fail "$1: std::terminate"
}
safe_count() { sed -n 's/^\([0-9]*\) of [0-9]* samples are safely stored.*/\1/p' "$1"; }
reused_count() { sed -n 's/^resume: \([0-9]*\) of [0-9]* samples already final.*/\1/p' "$1"; }
# resume_and_compare PRESET FILE REFERENCE SAFE LOG [args]: --resume reuses SAFE rows, equals REFERENCE.
resume_and_compare() {
  local preset="$1" file="$2" ref="$3" safe="$4" log="$5"; shift 5
  "$bin" run "$preset" --out "$file" --resume --progress none "$@" > /dev/null 2> "$log" || fail "--resume of $file"
  [ "$(reused_count "$log")" = "$safe" ] || fail "$log: resume reused $(reused_count "$log") rows, the message said $safe were safe"
  [ ! -e "$file.journal" ] || fail "$file.journal left after a complete run"
  same "$file" "$ref"
}
can_mount=0
if mount -t tmpfs -o size=64k tmpfs "$mnt" 2> /dev/null; then can_mount=1; umount "$mnt"; else echo "SKIP (cases 1, 2, 5, 6, 8): cannot mount a tmpfs here (needs root)"; fi
disk() { rm -rf "${mnt:?}"/*; mountpoint -q "$mnt" && umount "$mnt"; mount -t tmpfs -o "size=$1" tmpfs "$mnt" || fail "mount tmpfs size=$1"; }
grow() { mount -o remount,size=64m "$mnt" || fail "remount"; }

moon="$presets/deleo2022-map-moon-side-quick.toml"
liu="$presets/liu2022-fig13-14-lifetime-maps-quick.toml"
"$bin" run "$moon" --out "$dir/moon-ref.h5" --threads 1 --progress none > /dev/null 2>&1 || fail "reference run (moon side)"
"$bin" run "$liu" --out "$dir/liu-ref.h5" --threads 2 --progress none > /dev/null 2>&1 || fail "reference run (liu2022)"

if [ $can_mount -eq 1 ]; then
  echo "1. disk full mid-run"
  disk 400k
  # A checkpoint after every sample, so the disk fills between two of them, mid-run.
  "$bin" run "$moon" --out "$mnt/a.h5" --threads 1 --progress none --checkpoint-seconds 0 > /dev/null 2> "$dir/1.log"; rc=$?
  [ $rc -eq 4 ] || fail "case 1: exit $rc, expected 4"
  expect_failure "$dir/1.log" "No space left on device (ENOSPC)"
  safe=$(safe_count "$dir/1.log"); [ "${safe:-0}" -gt 0 ] || fail "case 1: no sample was safe before the disk filled; make the disk larger"
  [ "$safe" -lt 340 ] || fail "case 1: the disk filled too late to test mid-run"
  echo "   exit 4 with $safe of 340 safe"
  grow; resume_and_compare "$moon" "$mnt/a.h5" "$dir/moon-ref.h5" "$safe" "$dir/1r.log" --threads 1

  echo "2. disk full at the first flush"
  disk 80k
  "$bin" run "$liu" --out "$mnt/b.h5" --threads 2 --progress none > /dev/null 2> "$dir/2.log"; rc=$?
  [ $rc -eq 4 ] || fail "case 2: exit $rc, expected 4"
  expect_failure "$dir/2.log" "No space left on device (ENOSPC)"
  safe=$(safe_count "$dir/2.log"); echo "   exit 4 with $safe of 16 safe"
  grow; resume_and_compare "$liu" "$mnt/b.h5" "$dir/liu-ref.h5" "$safe" "$dir/2r.log" --threads 2
fi

echo "3. file-size limit in the middle of a flush (the file is torn)"
(ulimit -f 100; "$bin" run "$liu" --out "$dir/c.h5" --threads 2 --progress none > /dev/null 2> "$dir/3.log"); rc=$?
[ $rc -eq 4 ] || fail "case 3: exit $rc, expected 4 (153 would be SIGXFSZ)"
expect_failure "$dir/3.log" "File too large (EFBIG)"
grep -q "ulimit -f" "$dir/3.log" || fail "case 3: the remedy does not name the file-size limit"
safe=$(safe_count "$dir/3.log"); echo "   exit 4 with $safe of 16 safe"
resume_and_compare "$liu" "$dir/c.h5" "$dir/liu-ref.h5" "$safe" "$dir/3r.log" --threads 2
if grep -q "is unreadable" "$dir/3r.log"; then echo "   the torn file was rebuilt from its journal"; fi

echo "4. file-size limit when the file is created"
(ulimit -f 60; "$bin" run "$liu" --out "$dir/d.h5" --threads 2 --progress none > /dev/null 2> "$dir/4.log"); rc=$?
[ $rc -eq 4 ] || fail "case 4: exit $rc, expected 4"
expect_failure "$dir/4.log" "File too large (EFBIG)"
resume_and_compare "$liu" "$dir/d.h5" "$dir/liu-ref.h5" "$(safe_count "$dir/4.log")" "$dir/4r.log" --threads 2

if [ $can_mount -eq 1 ]; then
  echo "5. a shard into a full disk, resumed, merged"
  "$bin" run "$moon" --out "$dir/s2.h5" --shard 2/2 --threads 1 --progress none > /dev/null 2>&1 || fail "shard 2/2"
  disk 300k
  "$bin" run "$moon" --out "$mnt/s1.h5" --shard 1/2 --threads 1 --progress none --checkpoint-seconds 0 > /dev/null 2> "$dir/5.log"; rc=$?
  [ $rc -eq 4 ] || fail "case 5: exit $rc, expected 4"
  expect_failure "$dir/5.log" "No space left on device (ENOSPC)"
  grep -q -- "--shard 1/2 .*--resume" "$dir/5.log" || fail "case 5: the way on lost --shard"
  grow
  "$bin" run "$moon" --out "$mnt/s1.h5" --shard 1/2 --resume --threads 1 --progress none > /dev/null 2> "$dir/5r.log" || fail "case 5: shard --resume"
  [ "$(reused_count "$dir/5r.log")" = "$(safe_count "$dir/5.log")" ] || fail "case 5: the shard's resume reused other rows than the safe ones"
  "$bin" merge "$dir/merged.h5" "$mnt/s1.h5" "$dir/s2.h5" > /dev/null 2>&1 || fail "case 5: merge"
  same "$dir/merged.h5" "$dir/moon-ref.h5"

  echo "6. a merge into a full disk"
  cp "$mnt/s1.h5" "$dir/s1.h5"
  disk 200k
  "$bin" merge "$mnt/m.h5" "$dir/s1.h5" "$dir/s2.h5" > /dev/null 2> "$dir/6.log"; rc=$?
  [ $rc -eq 4 ] || fail "case 6: exit $rc, expected 4"
  expect_failure "$dir/6.log" "No space left on device (ENOSPC)"
  [ ! -e "$mnt/m.h5" ] || fail "case 6: the half-written merge was left behind"
  grow
  "$bin" merge "$mnt/m.h5" "$dir/s1.h5" "$dir/s2.h5" > /dev/null 2>&1 || fail "case 6: merge after freeing space"
  same "$mnt/m.h5" "$dir/moon-ref.h5"
fi

if [ $can_mount -eq 1 ] && command -v "${MPIEXEC:-mpirun}" > /dev/null 2>&1; then
  # A full disk rather than ulimit -f: the limit would apply to mpirun's own shared-memory files.
  echo "7. MPI: rank 0 writes into a full disk"
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_btl_vader_single_copy_mechanism=none
  disk 400k
  timeout 120 "${MPIEXEC:-mpirun}" --oversubscribe -n 3 "$bin" run "$moon" --out "$mnt/e.h5" --threads 1 --progress none --checkpoint-seconds 0 \
     > /dev/null 2> "$dir/7.log"; rc=$?
  [ $rc -eq 124 ] && fail "case 7: the MPI job hung after the write failure"
  [ $rc -eq 4 ] || fail "case 7: the MPI job exited $rc, expected 4"
  expect_failure "$dir/7.log" "No space left on device (ENOSPC)"
  grow; resume_and_compare "$moon" "$mnt/e.h5" "$dir/moon-ref.h5" "$(safe_count "$dir/7.log")" "$dir/7r.log" --threads 2
else
  echo "SKIP (case 7): no mpirun or no tmpfs"
fi

if [ $can_mount -eq 1 ]; then
  echo "8. a read-only surrogate cache"
  rm -rf "${mnt:?}"/*; umount "$mnt"; mount -t tmpfs -o size=1m,ro tmpfs "$mnt" || fail "mount a read-only tmpfs"
  PERILUNE_CACHE="$mnt/cache" "$bin" run "$here/surrogate-small.toml" --out "$dir/g.h5" --progress none > /dev/null 2> "$dir/8.log" \
    || fail "case 8: a read-only cache failed the run"
  [ "$(grep -c '^warning: gravity surrogate not cached' "$dir/8.log")" -eq 1 ] || fail "case 8: expected one 'not cached' warning"
  grep -q "Read-only file system (EROFS)" "$dir/8.log" || fail "case 8: the warning does not give the reason"
fi
echo "write failures: disk full, file-size limit, shard, merge, MPI, read-only cache: OK"
