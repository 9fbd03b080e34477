"""Snakemake adapter of saltpipe.stages.spin_shots.

By hand: python workflow/scripts/spin_shots.py [--configfile FILE]
"""
from saltpipe import stages

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("spin_shots", **command_line())
    stages.configure_logging(snakemake.log[0])
    stages.spin_shots(dict(snakemake.params.config), snakemake.input.run,
                      snakemake.output[0])
