"""Snakemake adapter of saltpipe.stages.sweep (results/sweep.nc).

By hand: python workflow/scripts/sweep.py --configfile FILE
"""
from pathlib import Path

from saltpipe import stages

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("sweep", **command_line())
    stages.configure_logging(snakemake.log[0])

    def by_case(paths):
        return {Path(p).stem: p for p in paths}

    stages.sweep(dict(snakemake.params.config), by_case(snakemake.input.analytic),
                 by_case(snakemake.input.numeric), by_case(snakemake.input.dc),
                 snakemake.output[0])
