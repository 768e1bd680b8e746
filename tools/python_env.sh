# Sourced by the tool wrappers (with $here set to the folder holding this file): picks a
# Python interpreter that has the Debian packages the tools need (h5py, numpy, matplotlib,
# ...) and puts the perilune Python package on PYTHONPATH. The first python3 on PATH may be
# another install without them, so /usr/bin/python3 (Debian's) is preferred. The package is
# <repo>/python in a checkout, <prefix>/lib/python3/dist-packages in an install.
for perilune_pkg in "${here:-.}/../python" "${here:-.}/../../../lib/python3/dist-packages"; do
  if [ -f "$perilune_pkg/perilune/__init__.py" ]; then
    PYTHONPATH="$(cd "$perilune_pkg" && pwd)${PYTHONPATH:+:$PYTHONPATH}"
    export PYTHONPATH
    break
  fi
done
perilune_python() {
  local modules="${1:-h5py numpy}"
  local check="import importlib,sys
for m in '$modules'.split(): importlib.import_module(m)"
  for py in /usr/bin/python3 python3; do
    if command -v "$py" >/dev/null 2>&1 && "$py" -c "$check" >/dev/null 2>&1; then
      echo "$py"
      return 0
    fi
  done
  echo "error: no Python interpreter with modules [$modules] found; run scripts/install-deps (Debian's python3-h5py, python3-numpy, python3-matplotlib, python3-xarray, python3-h5netcdf, python3-casacore)" >&2
  return 1
}
