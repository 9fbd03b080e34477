"""Snakemake adapter: figure 12 of the paper from its dataset.

By hand: python workflow/scripts/fig12.py [--configfile FILE]
"""
from saltpipe import io, plotting, stages
from saltpipe.plotting.analytic import fig12

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("fig12", **command_line())
    stages.configure_logging(snakemake.log[0])
    dataset = io.open_dataset(snakemake.input[0])
    plotting.save(fig12(dataset), snakemake.output, dpi=snakemake.params.dpi)
