"""Snakemake adapter: work-precision figure of the DC runs.

By hand: python workflow/scripts/fig_dc_convergence.py [--configfile FILE]
"""
from saltpipe import io, plotting, stages
from saltpipe.plotting.dc import work_precision

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("fig_dc_convergence", **command_line())
    stages.configure_logging(snakemake.log[0])
    studies = [io.open_dataset(p) for p in snakemake.input]
    plotting.save(work_precision(studies), snakemake.output, dpi=snakemake.params.dpi)
