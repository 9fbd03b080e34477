"""Snakemake adapter: a switch study's figure (rule fig_study_fluid_torque, and the rules
fig_study_random_bed and fig_study_collisions made from it: one script draws each study).

By hand: python workflow/scripts/fig_study_fluid_torque.py [--configfile FILE]
"""
from saltpipe import io
from saltpipe.plotting.studies import switch_study
from saltpipe.workflow import save_figures, snakemake_object

if __name__ == "__main__":
    snakemake = snakemake_object("fig_study_fluid_torque", globals())
    study = io.read_pipeline_file(snakemake.input.study, "switch_study")
    save_figures(switch_study(study), snakemake.output, snakemake.params.dpi)
