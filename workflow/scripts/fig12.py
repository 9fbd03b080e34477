"""Snakemake adapter: figure 12 of the paper from its dataset."""
from saltpipe import io, plotting
from saltpipe.plotting.analytic import fig12

if __name__ == "__main__":
    dataset = io.open_dataset(snakemake.input[0])  # noqa: F821 (injected by Snakemake)
    plotting.save(fig12(dataset), snakemake.output, dpi=snakemake.params.dpi)  # noqa: F821
