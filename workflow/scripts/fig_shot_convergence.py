"""Snakemake adapter: work-precision figure of the impact shots."""
from saltpipe import io, plotting
from saltpipe.plotting.rebound import shot_work_precision

if __name__ == "__main__":
    dataset = io.open_dataset(snakemake.input[0])  # noqa: F821 (injected by Snakemake)
    plotting.save(shot_work_precision(dataset), snakemake.output, dpi=snakemake.params.dpi)  # noqa: F821
