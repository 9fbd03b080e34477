"""Snakemake adapter: figure 2 of the paper from the rebound-law dataset."""
from saltpipe import io, plotting
from saltpipe.plotting.rebound import fig02

if __name__ == "__main__":
    dataset = io.open_dataset(snakemake.input[0])  # noqa: F821 (injected by Snakemake)
    plotting.save(fig02(dataset), snakemake.output, dpi=snakemake.params.dpi)  # noqa: F821
