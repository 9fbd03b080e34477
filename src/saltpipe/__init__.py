"""saltpipe: saltation over rigid bumpy beds in viscous shearing flows.

A reproducible pipeline for Valance & Berzi (J. Fluid Mech. 2022): periodic-trajectory
models, their stability and, in later stages, DEM impact shots and DC simulations.
"""
from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("saltpipe")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0+unknown"
