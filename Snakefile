# saltpipe: the reproduction of Valance & Berzi (J. Fluid Mech. 2022) as one workflow.
#
#   snakemake --cores 2                              # the paper's reproduction (config/config.yaml)
#   snakemake --cores 2 --configfile config/ci.yaml  # the reduced config, complete on its own
#   snakemake --cores 2 --configfile config/studies.yaml   # + every study beyond the paper
#   snakemake --cores 2 --config 'verification={lammps: true}'   # + the LAMMPS cross-check
#
# The config is validated with config/schema.yaml before any job is scheduled.

from snakemake.utils import min_version

# the oldest Snakemake saltpipe declares (pyproject.toml)
min_version("9.20.0")


# the description at the top of Snakemake's report (snakemake --report report.zip)
report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/kernels.smk"
include: "workflow/rules/rebound.smk"
include: "workflow/rules/dc.smk"
include: "workflow/rules/pt.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/verification.smk"
include: "workflow/rules/sweep.smk"
include: "workflow/rules/report.smk"


# Rules that only gather or draw other outputs and take a few seconds run where snakemake
# runs, not through a cluster's scheduler (--executor slurm): a submission would cost more
# than the job (in the SLURM smoke test, 5-10 s of queueing and start-up for 1-4 s of work).
localrules:
    rebound_law,
    pt_analytic,
    pt_trajectory,
    critical_shields,
    stability,
    dc_grid,
    dc_case,
    switch_study,
    report,
    fig02,
    fig_pt_main,
    fig_pt_profiles,
    fig_dc_pdf,
    fig12,
    fig13,
    fig14,
    fig_pt_convergence,
    fig_dc_convergence,
    fig_shot_convergence,
    fig_study_fluid_torque,
    fig_study_random_bed,
    fig_study_collisions,
    threshold_step,
    threshold_study,
    fig_study_threshold,
    fig_study_law_uncertainty,
    sweep,
    fig_sweep,


# What the default build makes (saltpipe.targets.all_targets): every case's PT families and
# stability, each DC grid's dataset, the paper's figures, the rebound law and its checks, the
# convergence studies, the report (results/report/index.html) and, each only when switched
# on, the cross-check against LAMMPS, the studies beyond the paper and the sweep. Which rule
# writes which file: saltpipe.targets.OUTPUTS, the path table (docs/outputs.md).
rule all:
    input:
        targets.all_targets(config),
