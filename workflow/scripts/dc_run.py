"""Snakemake adapter of saltpipe.stages.dc_run (resumes from its checkpoint).

By hand: python workflow/scripts/dc_run.py [--configfile FILE] case=St100_Sh0.05 value=0.012
"""
import os

os.environ.setdefault("NUMBA_NUM_THREADS", "1")   # one process per core (docs/numerics.md)

import sys  # noqa: E402

from saltpipe import io, stages  # noqa: E402

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("dc_run", **command_line())
    stages.configure_logging(snakemake.log[0])
    try:
        stages.dc_run(dict(snakemake.params.config), snakemake.output[0],
                      checkpoint=snakemake.params.checkpoint,
                      numeric_path=snakemake.input.get("numeric"),
                      main_numeric_path=snakemake.input.get("main_numeric"))
    except io.RunLocked as err:      # another process runs it: say so, no traceback
        stages.log.error("%s", err)
        sys.exit(f"saltpipe: {err}")
