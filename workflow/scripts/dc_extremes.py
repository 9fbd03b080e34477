"""Snakemake adapter of saltpipe.stages.dc_extremes.

By hand: python workflow/scripts/dc_extremes.py [--configfile FILE]
"""
from saltpipe import stages

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("dc_extremes", **command_line())
    stages.configure_logging(snakemake.log[0])
    stages.dc_extremes(dict(snakemake.params.config), snakemake.output[0])
