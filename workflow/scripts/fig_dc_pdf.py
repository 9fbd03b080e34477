"""Snakemake adapter: figures 9-11 (PDFs of the jumps of one DC run, with the numerical
PT); one job draws the three.

By hand: python workflow/scripts/fig_dc_pdf.py [--configfile FILE]
"""
from saltpipe import io
from saltpipe.plotting import dc
from saltpipe.workflow import save_figures, snakemake_object

if __name__ == "__main__":
    snakemake = snakemake_object("fig_dc_pdf", globals())
    run = io.read_pipeline_file(snakemake.input.run, "dc_run")
    numeric = io.read_pipeline_file(snakemake.input.numeric, "pt_numeric")
    save_figures((getattr(dc, f"fig{nn}")(run, numeric) for nn in snakemake.params.figures),
                 snakemake.output, snakemake.params.dpi)
