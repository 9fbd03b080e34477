"""The installed saltpipe's version, in a module of its own: the io stamps it on every file
without importing the package's __init__ (which imports the io on demand)."""
from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("saltpipe")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0+unknown"
