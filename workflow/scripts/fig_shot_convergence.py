"""Snakemake adapter: work-precision figure of the impact shots.

By hand: python workflow/scripts/fig_shot_convergence.py [--configfile FILE]
"""
from saltpipe import io
from saltpipe.plotting.rebound import shot_work_precision
from saltpipe.workflow import save_figures, snakemake_object

if __name__ == "__main__":
    snakemake = snakemake_object("fig_shot_convergence", globals())
    dataset = io.read_pipeline_file(snakemake.input[0], "shot_convergence")
    save_figures(shot_work_precision(dataset), snakemake.output, snakemake.params.dpi)
