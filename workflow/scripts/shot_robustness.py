"""Snakemake adapter of saltpipe.stages.shot_robustness.

By hand: python workflow/scripts/shot_robustness.py [--configfile FILE]
"""
from saltpipe import stages

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("shot_robustness", **command_line())
    stages.configure_logging(snakemake.log[0])
    stages.shot_robustness(dict(snakemake.params.config), snakemake.output[0])
