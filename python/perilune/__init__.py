"""Perilune in Python: define, validate, run and explore campaigns in-process, open results
files as xarray Datasets, and plot them.

    import perilune
    c = perilune.Campaign.from_toml("campaigns/presets/quickstart.toml")
    ds = c.run("results/quickstart.h5", threads=2)     # the file `perilune run` writes
    print(ds.lifetime_days.values)
    one = perilune.fly(c, sample=0, step_s=60.0)      # one sample in memory: trajectory + row

    ds = perilune.open_results("results/liu2022-fig13-14-lifetime-maps-quick.h5")
    ds.lifetime_days.sel(spacecraft_thrust_mN=20).plot()       # a map over (i, Omega)
    from perilune import plots, montecarlo_plots, coverage_plots   # each function: a Figure

The engine is the extension module perilune._core (pybind11 over the C++ library, the same code
as the `perilune` command line); open_results and the plots are pure Python over h5py, numpy,
xarray and matplotlib. MPI campaigns stay the command line's (`mpirun -n N perilune run ...`).
"""
import os as _os

# In a checkout the extension is built beside the package, in build/python/perilune/.
_built = _os.path.join(_os.path.dirname(_os.path.abspath(__file__)), "..", "..", "build", "python", "perilune")
if _os.path.isdir(_built):
    __path__.append(_os.path.normpath(_built))
try:  # the engine first: it must be the first to use HDF5 in the process (perilune._core)
    from perilune import _core  # noqa: F401
except ImportError:
    pass  # the results reader and the plots work without it; Campaign says how to build it

from perilune.results import open_results  # noqa: E402
from perilune.campaign import Campaign, CampaignError, RunRefused, Validation, WriteError, columns, fly, kinds  # noqa: E402

__all__ = ["Campaign", "CampaignError", "RunRefused", "Validation", "WriteError", "open_results", "fly", "columns", "kinds"]
__version__ = "0.1.0"

_PLOT_MODULES = ("plots", "montecarlo_plots", "coverage_plots")


def __getattr__(name):
    """perilune.plots, perilune.montecarlo_plots, perilune.coverage_plots on first use: matplotlib
    is imported only by a program that plots."""
    if name in _PLOT_MODULES:
        import importlib
        return importlib.import_module("perilune." + name)
    raise AttributeError(f"module 'perilune' has no attribute {name!r}")
