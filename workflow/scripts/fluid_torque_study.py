"""Snakemake adapter of saltpipe.stages.fluid_torque_study."""
from saltpipe import stages

if __name__ == "__main__":
    stages.configure_logging(snakemake.log[0])  # noqa: F821 (injected by Snakemake)
    stages.fluid_torque_study(dict(snakemake.params.config), list(snakemake.input.none),  # noqa: F821
                              list(snakemake.input.stokes), snakemake.input.numeric,  # noqa: F821
                              snakemake.output[0])  # noqa: F821
