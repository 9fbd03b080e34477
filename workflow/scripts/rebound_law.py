"""Snakemake adapter of saltpipe.stages.rebound_law.

By hand: python workflow/scripts/rebound_law.py [--configfile FILE]
"""
from saltpipe import stages

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("rebound_law", **command_line())
    stages.configure_logging(snakemake.log[0])
    stages.rebound_law(dict(snakemake.params.config), snakemake.input.shots,
                       snakemake.output[0])
