"""Discrete element method: the contact law, the rigid bumpy bed, the bounce of a sphere
on it, and the impact-shot experiment."""

from ..timing import install as _install_compile_clock

_install_compile_clock()   # numba compile time is measured apart (saltpipe.timing)
