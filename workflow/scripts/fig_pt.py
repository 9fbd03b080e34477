"""Snakemake adapter: figures 3-8 from the main case's PT datasets and, if the rule has a
`dc` input (with_dc on), the DC case dataset."""
from saltpipe import io, plotting
from saltpipe.plotting import pt

if __name__ == "__main__":
    nn = snakemake.wildcards.nn  # noqa: F821 (injected by Snakemake)
    analytic = io.open_dataset(snakemake.input.analytic)  # noqa: F821
    numeric = io.open_dataset(snakemake.input.numeric)  # noqa: F821
    has_dc = "dc" in snakemake.input.keys()  # noqa: F821
    dc = io.open_dataset(snakemake.input.dc) if has_dc else None  # noqa: F821
    draw = getattr(pt, f"fig{nn}")
    fig = draw(numeric, dc=dc) if nn in ("07", "08") else draw(analytic, numeric, dc=dc)
    plotting.save(fig, snakemake.output, dpi=snakemake.params.dpi)  # noqa: F821
