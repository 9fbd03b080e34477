"""Snakemake adapter: work-precision figure of the numerical PT.

By hand: python workflow/scripts/fig_pt_convergence.py [--configfile FILE]
"""
from saltpipe import io
from saltpipe.plotting.pt import work_precision
from saltpipe.workflow import save_figures, snakemake_object

if __name__ == "__main__":
    snakemake = snakemake_object("fig_pt_convergence", globals())
    dataset = io.read_pipeline_file(snakemake.input[0], "pt_convergence")
    save_figures(work_precision(dataset), snakemake.output, snakemake.params.dpi)
