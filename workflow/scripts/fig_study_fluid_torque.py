"""Snakemake adapter: the fluid-torque study's figure."""
from saltpipe import io, plotting
from saltpipe.plotting.studies import fluid_torque_study

if __name__ == "__main__":
    study = io.open_dataset(snakemake.input.study)  # noqa: F821 (injected by Snakemake)
    plotting.save(fluid_torque_study(study), snakemake.output, dpi=snakemake.params.dpi)  # noqa: F821
