"""Snakemake adapter of saltpipe.stages.lammps_verification.

By hand: python workflow/scripts/lammps_verification.py [--configfile FILE]
"""
from saltpipe import stages

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("lammps_verification", **command_line())
    stages.configure_logging(snakemake.log[0])
    stages.lammps_verification(dict(snakemake.params.config), snakemake.output[0])
