"""Snakemake adapter: work-precision figure of the DC runs.

By hand: python workflow/scripts/fig_dc_convergence.py [--configfile FILE]
"""
from saltpipe import io
from saltpipe.plotting.dc import work_precision
from saltpipe.workflow import save_figures, snakemake_object

if __name__ == "__main__":
    snakemake = snakemake_object("fig_dc_convergence", globals())
    studies = [io.read_pipeline_file(p, "dc_convergence") for p in snakemake.input]
    save_figures(work_precision(studies), snakemake.output, snakemake.params.dpi)
