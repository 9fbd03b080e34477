"""saltpipe: saltation over rigid bumpy beds in viscous shearing flows.

A reproducible pipeline for Valance & Berzi (J. Fluid Mech. 2022): periodic-trajectory
models, their stability and, in later stages, DEM impact shots and DC simulations.

saltpipe.open_results(kind, results="results") reads one kind of per-case output of a
sweep back as one object (saltpipe.io.results).
"""
from ._version import __version__

__all__ = ["__version__", "open_results"]


def __getattr__(name):
    # open_results imported on first use: `import saltpipe` loads neither xarray nor the io
    if name == "open_results":
        from .io.results import open_results

        return open_results
    raise AttributeError(f"module 'saltpipe' has no attribute {name!r}")
