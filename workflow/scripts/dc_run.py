"""Snakemake adapter of saltpipe.stages.dc_run (resumes from its checkpoint).

By hand: python workflow/scripts/dc_run.py [--configfile FILE] case=St100_Sh0.05 value=0.012
"""
import os

os.environ.setdefault("NUMBA_NUM_THREADS", "1")   # one process per core (docs/numerics.md)

from saltpipe import stages  # noqa: E402

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("dc_run", **command_line())
    stages.configure_logging(snakemake.log[0])
    stages.dc_run(dict(snakemake.params.config), snakemake.output[0],
                  checkpoint=snakemake.params.checkpoint)
