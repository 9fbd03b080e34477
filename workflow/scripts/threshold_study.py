"""Snakemake adapter of saltpipe.stages.threshold_study.

By hand: python workflow/scripts/threshold_study.py [--configfile FILE]
"""
from saltpipe import stages

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("threshold_study", **command_line())
    stages.configure_logging(snakemake.log[0])
    grid = snakemake.input.grid     # (none when the case has no DC grid)
    grid = grid if isinstance(grid, str) else next(iter(grid), None)
    stages.threshold_study(dict(snakemake.params.config), list(snakemake.input.steps),
                           list(snakemake.input.runs), grid, snakemake.input.numeric,
                           snakemake.output[0])
