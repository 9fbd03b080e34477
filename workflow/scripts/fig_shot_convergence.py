"""Snakemake adapter: work-precision figure of the impact shots.

By hand: python workflow/scripts/fig_shot_convergence.py [--configfile FILE]
"""
from saltpipe import io, plotting, stages
from saltpipe.plotting.rebound import shot_work_precision

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("fig_shot_convergence", **command_line())
    stages.configure_logging(snakemake.log[0])
    dataset = io.open_dataset(snakemake.input[0])
    plotting.save(shot_work_precision(dataset), snakemake.output, dpi=snakemake.params.dpi)
