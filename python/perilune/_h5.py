"""What every reader of the package shares (h5py only, no matplotlib): opening a results file,
its text attributes, the dimension-scale names of a dataset."""
import h5py


def open_file(path):
    """A results file for reading: as an SWMR reader (a file still being written), else plainly.
    File locking is off so a file another process writes can be read."""
    try:
        return h5py.File(path, "r", swmr=True, locking=False)
    except (OSError, ValueError):
        return h5py.File(path, "r", locking=False)


def text(v):
    return v.decode() if isinstance(v, bytes) else v


def scale_name(d, k, default=None):
    """Name of the dimension scale on axis k of dataset d ("<default>" without one)."""
    scales = d.dims[k]
    return text(h5py.h5ds.get_scale_name(scales[0].id)) if len(scales) else default
