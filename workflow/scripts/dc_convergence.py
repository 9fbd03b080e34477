"""Snakemake adapter of saltpipe.stages.dc_convergence.

By hand: python workflow/scripts/dc_convergence.py [--configfile FILE] knob=flight_step
"""
from saltpipe import stages

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("dc_convergence", **command_line())
    stages.configure_logging(snakemake.log[0])
    stages.dc_convergence(dict(snakemake.params.config), snakemake.wildcards.knob,
                          snakemake.output[0])
