"""Snakemake adapter: figures 9-11 (PDFs of the jumps of one DC run, with the numerical PT)."""
from saltpipe import io, plotting
from saltpipe.plotting import dc

if __name__ == "__main__":
    nn = snakemake.wildcards.nn  # noqa: F821 (injected by Snakemake)
    if nn not in ("09", "10", "11"):
        raise ValueError(f"fig_dc_pdf draws figures 09, 10 and 11, not {nn!r}")
    run = io.open_dataset(snakemake.input.run)  # noqa: F821
    numeric = io.open_dataset(snakemake.input.numeric)  # noqa: F821
    fig = getattr(dc, f"fig{nn}")(run, numeric)
    plotting.save(fig, snakemake.output, dpi=snakemake.params.dpi)  # noqa: F821
