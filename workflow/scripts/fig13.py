"""Snakemake adapter: figure 13 of the paper from its dataset.

By hand: python workflow/scripts/fig13.py [--configfile FILE]
"""
from saltpipe import io, plotting, stages
from saltpipe.plotting.analytic import fig13

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("fig13", **command_line())
    stages.configure_logging(snakemake.log[0])
    dataset = io.open_dataset(snakemake.input[0])
    plotting.save(fig13(dataset), snakemake.output, dpi=snakemake.params.dpi)
