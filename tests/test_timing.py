"""saltpipe.timing: numba's compilation is measured apart from the work it times."""
import numpy as np
from numba import njit

from saltpipe import timing


def test_a_timer_around_a_first_call_reports_the_compilation_apart():
    """A function defined here (so never in numba's cache) compiles inside the timer: the
    compile time shows up apart, and the timer's seconds exclude it."""
    @njit
    def total(a):       # (a fresh closure: numba compiles it on the first call)
        s = 0.0
        for v in a:
            s += v * v
        return s

    before = timing.compiled_functions()
    with timing.Timer() as first:
        total(np.arange(10.0))
    with timing.Timer() as second:
        total(np.arange(10.0))
    assert timing.compiled_functions() > before
    assert first.compile_seconds > 0.01                  # numba takes > 10 ms for any function
    assert first.seconds <= first.wall - first.compile_seconds + 1e-12
    assert first.seconds < 0.5 * first.compile_seconds   # the call itself is microseconds
    assert second.compile_seconds == 0.0 and second.seconds == second.wall


def test_the_log_line_reads_back():
    line = timing.COMPILE_LINE.format(seconds=12.345, functions=7)
    assert timing.parse_compile_time("x\n" + line + "\n") == 12.35
    assert timing.parse_compile_time("no such line") is None
