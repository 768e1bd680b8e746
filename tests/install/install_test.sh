#!/usr/bin/env bash
# Installed like a field tool: `cmake --install` into a temporary prefix, then from a folder
# outside the checkout the installed binary runs the installed quick-start preset with the
# gravity model found in <prefix>/share/perilune/data (PERILUNE_DATA unset), without a
# warning; the installed perilune-plot draws it through the installed Python package; and the
# Debian package (cpack) holds the same tree, runs from its extracted root, and depends on the
# Debian packages the build linked.
# Usage: install_test.sh BUILD_DIR SOURCE_ROOT
set -euo pipefail
build=$(cd "$1" && pwd); root=$(cd "$2" && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
unset PERILUNE_DATA PYTHONPATH

prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" > "$work/install.log" || { cat "$work/install.log"; fail "cmake --install"; }
for f in bin/perilune bin/perilune-plot bin/perilune-compare bin/perilune-convert-de405 \
         share/perilune/presets/quickstart.toml share/perilune/tools/perilune_plot.py share/perilune/data/README.txt \
         lib/python3/dist-packages/perilune/__init__.py lib/python3/dist-packages/perilune/campaign.py share/doc/perilune/README.md share/doc/perilune/reference/results-file.md; do
  [ -e "$prefix/$f" ] || fail "not installed: $f"
done

# The gravity model where an installed Perilune looks for data (found beside the checkout here).
lp=""
for d in "$root/data" "$root/../shared/data"; do
  for n in LP165P.cof jgl165p1.sha lp165p.cof; do
    for s in "" gravity/; do [ -z "$lp" ] && [ -f "$d/$s$n" ] && lp="$d/$s$n"; done
  done
done
[ -n "$lp" ] || fail "no LP165P file beside the checkout to install as data"

run_quickstart() {  # PREFIX LABEL: the quick-start from a folder outside the checkout
  local p="$1" label="$2" out="$work/run-$2"
  ln -sf "$(readlink -f "$lp")" "$p/share/perilune/data/$(basename "$lp")"
  mkdir -p "$out"
  (cd "$out" && "$p/bin/perilune" run "$p/share/perilune/presets/quickstart.toml" > stdout.log 2> stderr.log) ||
    { cat "$out/stderr.log"; fail "$label: the installed quick-start failed"; }
  [ -f "$out/results/quickstart.h5" ] || fail "$label: no results/quickstart.h5 in the working folder"
  if grep -qi "warning" "$out/stderr.log"; then cat "$out/stderr.log"; fail "$label: the quick-start printed a warning"; fi
  /usr/bin/python3 - "$out/results/quickstart.h5" "$p/share/perilune/data" <<'PY' || fail "$label: gravity not read from the prefix"
import sys, h5py
with h5py.File(sys.argv[1], "r") as f:
    got = f.attrs["gravity_file"]
    got = got.decode() if isinstance(got, bytes) else got
assert got.startswith(sys.argv[2]), (got, sys.argv[2])
PY
  (cd "$out" && "$p/bin/perilune-plot" elements results/quickstart.h5 --out elements.png > /dev/null) ||
    fail "$label: the installed perilune-plot failed"
  [ "$(stat -c %s "$out/elements.png")" -gt 15000 ] || fail "$label: the plot is empty"
  (cd "$out" && PYTHONPATH="$p/lib/python3/dist-packages" /usr/bin/python3 -c \
     "import perilune, sys; assert perilune.__file__.startswith(sys.argv[1]), perilune.__file__; print(perilune.open_results('results/quickstart.h5').lifetime_days.dims)" \
     "$p" > py.log) || fail "$label: import perilune from the prefix"
  grep -q "('sample',)" "$out/py.log" || fail "$label: open_results: $(cat "$out/py.log")"
  # The Python API in-process: the installed preset run from Python equals the CLI's file.
  (cd "$out" && PYTHONPATH="$p/lib/python3/dist-packages" /usr/bin/python3 -c \
     "import perilune, sys; c = perilune.Campaign.from_toml(sys.argv[1]); ds = c.run('q.h5', threads=2, progress=False); print(ds.lifetime_days.values)" \
     "$p/share/perilune/presets/quickstart.toml" > api.log 2>&1) || { cat "$out/api.log"; fail "$label: perilune.Campaign.run"; }
  /usr/bin/python3 -c "import sys; sys.path.insert(0, '$root/tests/python'); from results_digest import differing; bad, n = differing('$out/q.h5', '$out/results/quickstart.h5'); sys.exit(1 if bad else 0)" ||
    fail "$label: the file Campaign.run wrote differs from perilune run's"
  echo "$label: the quick-start ran from $out, data from $p/share/perilune/data, plot, package and Campaign.run OK ($(tail -1 "$out/api.log"))"
}
run_quickstart "$prefix" "cmake --install"

# pip: the package and its extension built through CMake (setup.py; the build tree reused, so it
# only links), installed into a folder and run from outside the checkout like the others.
pipdir="$work/pip"
(cd "$root" && PERILUNE_CMAKE_BUILD_DIR="$build" /usr/bin/python3 -m pip install --no-build-isolation --no-deps --target "$pipdir" . \
   > "$work/pip.log" 2>&1) || { cat "$work/pip.log"; fail "pip install ."; }
[ -n "$(ls "$pipdir"/perilune/_core*.so 2> /dev/null)" ] || fail "pip install: no perilune/_core extension"
mkdir -p "$work/run-pip"
(cd "$work/run-pip" && PYTHONPATH="$pipdir" /usr/bin/python3 -c \
   "import perilune, sys; assert perilune.__file__.startswith(sys.argv[2]); c = perilune.Campaign.from_toml(sys.argv[1]); ds = c.run('q.h5', threads=2, progress=False); print(ds.lifetime_days.values)" \
   "$prefix/share/perilune/presets/quickstart.toml" "$pipdir" > api.log 2>&1) || { cat "$work/run-pip/api.log"; fail "pip: Campaign.run"; }
/usr/bin/python3 -c "import sys; sys.path.insert(0, '$root/tests/python'); from results_digest import differing; bad, n = differing('$work/run-pip/q.h5', '$work/run-cmake --install/results/quickstart.h5'); sys.exit(1 if bad else 0)" ||
  fail "pip: the file Campaign.run wrote differs from perilune run's"
echo "pip install .: the package ran from $pipdir, the file equals perilune run's"

# The Debian package: its tree, its dependencies, and the same run from the extracted root.
(cd "$work" && cpack -G DEB --config "$build/CPackConfig.cmake" -B "$work/deb" > cpack.log 2>&1) ||
  { cat "$work/cpack.log"; fail "cpack -G DEB"; }
deb=$(ls "$work"/deb/perilune_*.deb 2> /dev/null | head -1)
[ -n "$deb" ] || fail "no perilune_*.deb"
depends=$(dpkg-deb -f "$deb" Depends)
for want in libhdf5 libtbb liberfa python3-h5py; do
  echo "$depends" | grep -q "$want" || fail ".deb Depends lacks $want: $depends"
done
dpkg-deb -x "$deb" "$work/debroot"
run_quickstart "$work/debroot/usr" ".deb ($(basename "$deb"))"
echo "Depends: $depends"
