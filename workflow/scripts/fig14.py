"""Snakemake adapter: figure 14 from the numerical and analytical PT of its cases."""
from saltpipe import io, plotting
from saltpipe.plotting.pt import fig14

if __name__ == "__main__":
    numerics = [io.open_dataset(p) for p in snakemake.input.numeric]  # noqa: F821
    analytics = [io.open_dataset(p) for p in snakemake.input.analytic]  # noqa: F821
    plotting.save(fig14(numerics, analytics), snakemake.output, dpi=snakemake.params.dpi)  # noqa: F821
