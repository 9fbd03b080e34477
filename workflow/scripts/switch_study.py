"""Snakemake adapter of saltpipe.stages.switch_study (fluid_torque, random_bed, collisions).

By hand: python workflow/scripts/switch_study.py [--configfile FILE]
"""
from saltpipe import stages

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("switch_study", **command_line())
    stages.configure_logging(snakemake.log[0])
    stages.switch_study(dict(snakemake.params.config), list(snakemake.input.baseline),
                        list(snakemake.input.switched), snakemake.input.numeric,
                        snakemake.output[0])
