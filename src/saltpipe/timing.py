"""Wall-clock timers that keep numba's compilation out of what they measure.

Every cost saltpipe stores (a `wall_time` in a netCDF file, a benchmark's figure) is meant
to be the solver's work, not the compiler's. The stages compile their kernels before the
first timer (a tiny call); as a backstop, and to report compile time apart, this module
listens to numba's compile events (numba.core.event, "numba:compile": broadcast only when a
function is compiled, not when it is loaded from the cache):

- compile_seconds(): numba compilation in this process so far (outermost compiles only: a
  callee compiled inside its caller is counted once);
- Timer: a context manager whose `seconds` is the wall time minus the compilation inside
  it, with `compile_seconds` for that compilation apart;
- log_compile_time_at_exit(): one log line at process exit, "numba compilation: X s", which
  the report's cost table reads from each job's log.

The clock starts when a package with numba kernels is imported (saltpipe.dem and
saltpipe.dc call install()), so a job that never imports numba (a figure) does not pay for
importing it, and reports 0 s.
"""
from __future__ import annotations

import atexit
import logging
import re
import time

log = logging.getLogger("saltpipe.timing")

#: the line log_compile_time_at_exit writes, as the report reads it back
COMPILE_LINE = "numba compilation: {seconds:.2f} s ({functions} functions compiled, not cached)"
COMPILE_PATTERN = re.compile(r"numba compilation: ([0-9.]+) s \((\d+) functions")

_clock = None


def install():
    """Start the process's compile clock (registered with numba once; idempotent)."""
    global _clock
    if _clock is None:
        from numba.core import event

        class _CompileClock(event.Listener):
            def __init__(self):
                self.depth, self.started, self.total, self.functions = 0, 0.0, 0.0, 0

            def on_start(self, _event):
                if self.depth == 0:
                    self.started = time.perf_counter()
                self.depth += 1
                self.functions += 1

            def on_end(self, _event):
                self.depth -= 1
                if self.depth == 0:
                    self.total += time.perf_counter() - self.started

        _clock = _CompileClock()
        event.register("numba:compile", _clock)
    return _clock


def compile_seconds() -> float:
    """Seconds this process has spent compiling numba functions so far (since the first
    call of anything in this module)."""
    clock = install()
    extra = time.perf_counter() - clock.started if clock.depth else 0.0
    return clock.total + extra


def compiled_functions() -> int:
    """Functions numba has compiled in this process so far (cache loads excluded)."""
    return install().functions


class Timer:
    """with Timer() as t: ...; then t.seconds (wall time without compilation),
    t.compile_seconds (the numba compilation inside the block) and t.wall (both)."""

    def __enter__(self):
        self._compile0 = compile_seconds()
        self._start = time.perf_counter()
        return self

    def __exit__(self, *exc):
        self.wall = time.perf_counter() - self._start
        self.compile_seconds = compile_seconds() - self._compile0
        self.seconds = max(self.wall - self.compile_seconds, 0.0)
        return False


_exit_logged = False


def log_compile_time_at_exit() -> None:
    """At process exit, log how long numba compiled in this process (COMPILE_LINE)."""
    global _exit_logged
    if not _exit_logged:
        _exit_logged = True
        atexit.register(_log_compile_time)


def _log_compile_time():
    seconds, functions = (0.0, 0) if _clock is None else (compile_seconds(), _clock.functions)
    log.info(COMPILE_LINE.format(seconds=seconds, functions=functions))


def parse_compile_time(text: str) -> float | None:
    """The compile time a job's log reports (the last COMPILE_LINE), None if none."""
    found = COMPILE_PATTERN.findall(text)
    return float(found[-1][0]) if found else None
