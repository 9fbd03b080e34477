"""Snakemake adapter: the threshold study's figure.

By hand: python workflow/scripts/fig_study_threshold.py [--configfile FILE]
"""
from saltpipe import io
from saltpipe.plotting.studies import threshold_study
from saltpipe.workflow import save_figures, snakemake_object

if __name__ == "__main__":
    snakemake = snakemake_object("fig_study_threshold", globals())
    study = io.read_pipeline_file(snakemake.input.study, "threshold_study")
    save_figures(threshold_study(study), snakemake.output, snakemake.params.dpi)
