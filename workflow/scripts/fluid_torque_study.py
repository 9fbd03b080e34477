"""Snakemake adapter of saltpipe.stages.fluid_torque_study.

By hand: python workflow/scripts/fluid_torque_study.py [--configfile FILE]
"""
from saltpipe import stages

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("fluid_torque_study", **command_line())
    stages.configure_logging(snakemake.log[0])
    stages.fluid_torque_study(dict(snakemake.params.config), list(snakemake.input.none),
                              list(snakemake.input.stokes), snakemake.input.numeric,
                              snakemake.output[0])
