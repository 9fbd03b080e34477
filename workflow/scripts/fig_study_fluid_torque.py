"""Snakemake adapter: a switch study's figure (rule fig_study_fluid_torque, and the rules
fig_study_random_bed and fig_study_collisions made from it: one script draws each study).

By hand: python workflow/scripts/fig_study_fluid_torque.py [--configfile FILE]
"""
from saltpipe import io, plotting, stages
from saltpipe.plotting.studies import switch_study

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("fig_study_fluid_torque", **command_line())
    stages.configure_logging(snakemake.log[0])
    study = io.open_dataset(snakemake.input.study)
    plotting.save(switch_study(study), snakemake.output, dpi=snakemake.params.dpi)
