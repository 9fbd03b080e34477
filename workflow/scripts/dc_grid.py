"""Snakemake adapter of saltpipe.stages.dc_grid (checkpoint: a fold_fractions DC grid).

By hand: python workflow/scripts/dc_grid.py [--configfile FILE] case=St100_Sh0.05
"""
from saltpipe import stages

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("dc_grid", **command_line())
    stages.configure_logging(snakemake.log[0])
    stages.dc_grid(dict(snakemake.params.config), snakemake.input.numeric, snakemake.output[0])
