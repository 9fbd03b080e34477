"""Snakemake adapter: figures 3-8 from the main case's numerical PT, its analytical PT
(figures 3-6) and, if the rule has a `dc` input (with_dc on), the DC case dataset."""
from saltpipe import io, plotting
from saltpipe.plotting import pt

if __name__ == "__main__":
    nn = snakemake.wildcards.nn  # noqa: F821 (injected by Snakemake)
    numeric = io.open_dataset(snakemake.input.numeric)  # noqa: F821
    has_dc = "dc" in snakemake.input.keys()  # noqa: F821
    dc = io.open_dataset(snakemake.input.dc) if has_dc else None  # noqa: F821
    draw = getattr(pt, f"fig{nn}")
    if nn in ("07", "08"):
        fig = draw(numeric, dc=dc)
    else:
        fig = draw(io.open_dataset(snakemake.input.analytic), numeric, dc=dc)  # noqa: F821
    plotting.save(fig, snakemake.output, dpi=snakemake.params.dpi)  # noqa: F821
