"""Snakemake adapter: work-precision figure of the numerical PT.

By hand: python workflow/scripts/fig_pt_convergence.py [--configfile FILE]
"""
from saltpipe import io, plotting, stages
from saltpipe.plotting.pt import work_precision

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("fig_pt_convergence", **command_line())
    stages.configure_logging(snakemake.log[0])
    dataset = io.open_dataset(snakemake.input[0])
    plotting.save(work_precision(dataset), snakemake.output, dpi=snakemake.params.dpi)
