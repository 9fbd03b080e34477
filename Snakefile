# saltpipe: the reproduction of Valance & Berzi (J. Fluid Mech. 2022) as one workflow.
#
#   snakemake --cores 2                              # the paper's reproduction (config/config.yaml)
#   snakemake --cores 2 --configfile config/ci.yaml  # the reduced config, complete on its own
#   snakemake --cores 2 --configfile config/studies.yaml   # + every study beyond the paper
#   snakemake --cores 2 --config 'verification={lammps: true}'   # + the LAMMPS cross-check
#
# The config is validated with config/schema.yaml before any job is scheduled.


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


rule all:
    input:
        expand("results/pt_analytic/{case}.nc", case=CASES),
        expand("results/pt_numeric/{case}.nc", case=CASES),
        expand("results/stability/{case}.nc", case=CASES),
        "results/convergence/pt_numeric_extremes.nc",
        expand(
            "results/figures/convergence_{name}.{ext}",
            ext=FIGURE_FORMATS,
            name=["pt_numeric", "dc"],
        ),
        "results/convergence/dc_extremes.nc",
        "results/report/index.html",
        "results/convergence/impact_shots.nc",
        expand("results/figures/convergence_impact_shots.{ext}", ext=FIGURE_FORMATS),
        "results/pt_analytic/critical_shields.nc",
        "results/rebound/law.nc",
        "results/rebound/sensitivity.nc",
        "results/rebound/robustness.nc",
        *(["results/rebound/spin_shots.nc"] if WITH_DC else []),
        expand("results/dc/{case}.nc", case=DC_CASES),
        expand("results/figures/fig{nn}.{ext}", ext=FIGURE_FORMATS, nn=PAPER_FIGURES),
        VERIFICATION_TARGETS,  # results/verification/lammps.nc when verification.lammps is on
        # the studies beyond the paper's model, each only when switched on
        [f for study in SWITCH_ON for f in switch_study_outputs(study)],
        ([THRESHOLD_STUDY] + expand("results/figures/study_threshold.{ext}", ext=FIGURE_FORMATS))
        if THRESHOLD_ON
        else [],
        (
            [LAW_UNCERTAINTY_STUDY]
            + expand("results/figures/study_law_uncertainty.{ext}", ext=FIGURE_FORMATS)
        )
        if LAW_UNCERTAINTY_ON
        else [],
        # the sweep as one result, only with a sweep section
        (
            [SWEEP_FILE]
            + expand("results/figures/{name}.{ext}", name=SWEEP_FIGURES, ext=FIGURE_FORMATS)
        )
        if SWEEP_ON
        else [],
