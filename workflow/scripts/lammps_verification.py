"""Snakemake adapter of saltpipe.stages.lammps_verification (runs by hand too: see the function)."""
from saltpipe import stages

if __name__ == "__main__":
    stages.configure_logging(snakemake.log[0])  # noqa: F821 (injected by Snakemake)
    stages.lammps_verification(dict(snakemake.params.config), snakemake.output[0])  # noqa: F821
