"""Snakemake adapter: figures 9-11 (PDFs of the jumps of one DC run, with the numerical
PT); one job draws the three.

By hand: python workflow/scripts/fig_dc_pdf.py [--configfile FILE]
"""
from saltpipe import io, plotting, stages
from saltpipe.plotting import dc

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("fig_dc_pdf", **command_line())
    stages.configure_logging(snakemake.log[0])
    run = io.open_dataset(snakemake.input.run)
    numeric = io.open_dataset(snakemake.input.numeric)
    formats = len(snakemake.output) // len(snakemake.params.figures)
    for k, nn in enumerate(snakemake.params.figures):
        fig = getattr(dc, f"fig{nn}")(run, numeric)
        plotting.save(fig, snakemake.output[k * formats:(k + 1) * formats], dpi=snakemake.params.dpi)
