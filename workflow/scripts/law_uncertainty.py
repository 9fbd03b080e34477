"""Snakemake adapter of saltpipe.stages.law_uncertainty.

By hand: python workflow/scripts/law_uncertainty.py [--configfile FILE]
"""
from saltpipe import stages

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("law_uncertainty", **command_line())
    stages.configure_logging(snakemake.log[0])
    stages.law_uncertainty(dict(snakemake.params.config), snakemake.input.law, snakemake.output[0])
