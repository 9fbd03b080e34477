"""Snakemake adapter: the rebound-law uncertainty study's figure.

By hand: python workflow/scripts/fig_study_law_uncertainty.py [--configfile FILE]
"""
from saltpipe import io
from saltpipe.plotting.studies import law_uncertainty_study
from saltpipe.workflow import save_figures, snakemake_object

if __name__ == "__main__":
    snakemake = snakemake_object("fig_study_law_uncertainty", globals())
    study = io.read_pipeline_file(snakemake.input.study, "law_uncertainty")
    save_figures(law_uncertainty_study(study), snakemake.output, snakemake.params.dpi)
