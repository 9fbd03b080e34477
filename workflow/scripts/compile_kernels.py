"""Snakemake adapter of saltpipe.stages.compile_kernels.

By hand: python workflow/scripts/compile_kernels.py [--configfile FILE] kernels=dc
"""
from saltpipe import stages

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("compile_kernels", **command_line())
    stages.configure_logging(snakemake.log[0])
    stages.compile_kernels(snakemake.wildcards.kernels, snakemake.output[0])
