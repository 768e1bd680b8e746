"""Perilune results in Python: open a results file as an xarray.Dataset, and plot it.

    import perilune
    ds = perilune.open_results("results/liu2022-fig13-14-lifetime-maps-quick.h5")
    ds.lifetime_days.sel(spacecraft_thrust_mN=20).plot()       # a map over (i, Omega)

    from perilune import plots, montecarlo_plots
    plots.lifetime_map("F.h5", select={"spacecraft_thrust_mN": 20}, out="map.png")
    montecarlo_plots.distribution("F.h5", "total_delta_v_mps", by="control_band_km")

Pure Python over h5py, numpy, xarray and matplotlib (Debian: python3-h5py, python3-xarray,
python3-matplotlib); plots and the results reader import only what they use.
"""
from perilune.results import open_results

__all__ = ["open_results"]
__version__ = "0.1.0"
