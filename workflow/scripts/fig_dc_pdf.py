"""Snakemake adapter: figures 9-11 (PDFs of the jumps of one DC run, with the numerical PT).

By hand: python workflow/scripts/fig_dc_pdf.py [--configfile FILE] nn=09
"""
from saltpipe import io, plotting
from saltpipe.plotting import dc

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("fig_dc_pdf", **command_line())
    nn = snakemake.wildcards.nn
    if nn not in ("09", "10", "11"):
        raise ValueError(f"fig_dc_pdf draws figures 09, 10 and 11, not {nn!r}")
    run = io.open_dataset(snakemake.input.run)
    numeric = io.open_dataset(snakemake.input.numeric)
    fig = getattr(dc, f"fig{nn}")(run, numeric)
    plotting.save(fig, snakemake.output, dpi=snakemake.params.dpi)
