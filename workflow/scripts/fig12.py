"""Snakemake adapter: figure 12 of the paper from its dataset.

By hand: python workflow/scripts/fig12.py [--configfile FILE]
"""
from saltpipe import io
from saltpipe.plotting.analytic import fig12
from saltpipe.workflow import save_figures, snakemake_object

if __name__ == "__main__":
    snakemake = snakemake_object("fig12", globals())
    dataset = io.read_pipeline_file(snakemake.input[0], "pt_trajectory")
    save_figures(fig12(dataset), snakemake.output, snakemake.params.dpi)
