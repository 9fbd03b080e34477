"""Snakemake adapter of saltpipe.stages.dc_run (resumes from its checkpoint), for dc_run and
the rules made from it (study_run, threshold_run, dc_check_run).

The job hands its run to a warm worker process (saltpipe.worker: the imports and numba's
kernels loaded once for many runs, the same bits); SALTPIPE_WORKERS=0 runs it here.

By hand: python workflow/scripts/dc_run.py [--configfile FILE] case=St100_Sh0.05 value=0.012
"""
import os

os.environ.setdefault("NUMBA_NUM_THREADS", "1")   # one process per core (docs/numerics.md)

import sys  # noqa: E402

from saltpipe import worker  # noqa: E402  (the standard library only: a thin job)


def run_here(kwargs: dict, log: str) -> int:
    """The run in this process (no worker): as the worker runs it."""
    from saltpipe import io, stages

    stages.configure_logging(log)
    try:
        stages.dc_run(**kwargs)
    except io.RunLocked as err:      # another process runs it: say so, no traceback
        stages.log.error("%s", err)
        sys.exit(f"saltpipe: {err}")
    return 0


if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("dc_run", **command_line())
    kwargs = {"section": dict(snakemake.params.config), "output": snakemake.output[0],
              "checkpoint": snakemake.params.checkpoint,
              "numeric_path": snakemake.input.get("numeric"),
              "main_numeric_path": snakemake.input.get("main_numeric")}
    log = snakemake.log[0]
    sys.exit(worker.submit("dc_run", kwargs, log, inline=lambda: run_here(kwargs, log)))
