"""Snakemake adapter: figures 3-8 (PT parts) from the main case's PT datasets."""
from saltpipe import io, plotting
from saltpipe.plotting import pt

if __name__ == "__main__":
    nn = snakemake.wildcards.nn  # noqa: F821 (injected by Snakemake)
    analytic = io.open_dataset(snakemake.input.analytic)  # noqa: F821
    numeric = io.open_dataset(snakemake.input.numeric)  # noqa: F821
    draw = getattr(pt, f"fig{nn}")
    fig = draw(numeric) if nn in ("07", "08") else draw(analytic, numeric)
    plotting.save(fig, snakemake.output, dpi=snakemake.params.dpi)  # noqa: F821
