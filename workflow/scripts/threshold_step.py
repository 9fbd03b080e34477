"""Snakemake adapter of saltpipe.stages.threshold_step (a step of the threshold study's
bisection, checkpoint threshold_step).

By hand: python workflow/scripts/threshold_step.py [--configfile FILE] case=St100_Sh0.05 step=1
"""
from saltpipe import stages

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("threshold_step", **command_line())
    stages.configure_logging(snakemake.log[0])
    stages.threshold_step(dict(snakemake.params.config), snakemake.input.get("state"),
                          list(snakemake.input.runs), snakemake.output[0])
