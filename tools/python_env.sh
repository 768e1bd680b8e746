# Sourced by scripts: picks a Python interpreter that has the Debian packages the tools
# need (h5py, numpy, matplotlib, ...). The first python3 on PATH may be another install
# without them, so /usr/bin/python3 (Debian's) is preferred.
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
