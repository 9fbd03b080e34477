"""Snakemake adapter: figure 13 of the paper from its dataset."""
from saltpipe import io, plotting
from saltpipe.plotting.analytic import fig13

if __name__ == "__main__":
    dataset = io.open_dataset(snakemake.input[0])  # noqa: F821 (injected by Snakemake)
    plotting.save(fig13(dataset), snakemake.output, dpi=snakemake.params.dpi)  # noqa: F821
