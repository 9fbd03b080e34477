"""Snakemake adapter of saltpipe.stages.shot_sensitivity.

By hand: python workflow/scripts/shot_sensitivity.py [--configfile FILE]
"""
from saltpipe import stages

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("shot_sensitivity", **command_line())
    stages.configure_logging(snakemake.log[0])
    stages.shot_sensitivity(dict(snakemake.params.config), snakemake.output[0])
