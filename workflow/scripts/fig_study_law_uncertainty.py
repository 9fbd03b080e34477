"""Snakemake adapter: the rebound-law uncertainty study's figure.

By hand: python workflow/scripts/fig_study_law_uncertainty.py [--configfile FILE]
"""
from saltpipe import io, plotting, stages
from saltpipe.plotting.studies import law_uncertainty_study

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("fig_study_law_uncertainty", **command_line())
    stages.configure_logging(snakemake.log[0])
    study = io.open_dataset(snakemake.input.study)
    plotting.save(law_uncertainty_study(study), snakemake.output, dpi=snakemake.params.dpi)
