"""Snakemake adapter of saltpipe.stages.impact_shots.

By hand: python workflow/scripts/impact_shots.py [--configfile FILE]
"""
from saltpipe import stages

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("impact_shots", **command_line())
    stages.configure_logging(snakemake.log[0])
    stages.impact_shots(dict(snakemake.params.config), snakemake.output[0])
