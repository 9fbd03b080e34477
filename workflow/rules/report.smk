# The accuracy, cost and robustness report: built from the outputs and benchmark files only.

PAPER_FIGURES = ["02", "03", "04", "05", "06", "07", "08", "12", "13", "14"] + (
    ["09", "10", "11"] if WITH_DC else [])

# every job's benchmark file, as the rules name them (see bench() in common.smk)
REPORT_BENCHMARKS = (
    [bench(r) for r in ("impact_shots", "rebound_law", "shot_sensitivity", "shot_robustness",
                        *(["spin_shots"] if WITH_DC else []),
                        "critical_shields", "pt_trajectory", "pt_convergence", "pt_extremes",
                        "dc_extremes", "shot_convergence", "fig02", "fig12", "fig13", "fig14",
                        "fig_pt_convergence", "fig_dc_convergence", "fig_shot_convergence")]
    + [bench(r, c) for r in ("pt_analytic", "pt_numeric", "stability") for c in CASES]
    + [bench("dc_run", f"{c}/M{v}") for c in DC_CASES for v in DC_GRID[c]]
    + [bench("dc_case", c) for c in DC_CASES]
    + [bench("dc_convergence", k) for k in DC_KNOBS]
    + [bench("fig_pt_main", f"fig{nn}") for nn in ("03", "04", "05", "06", "07", "08")]
    + [bench("fig_dc_pdf", f"fig{nn}") for nn in (("09", "10", "11") if WITH_DC else ())]
    + ([bench("lammps_verification")] if WITH_LAMMPS else [])
    + ([bench("fluid_torque_run", f"{FLUID_TORQUE_CASE}/M{v}") for v in FLUID_TORQUE_VALUES]
       + [bench("fluid_torque_study"), bench("fig_study_fluid_torque")] if FLUID_TORQUE_ON else [])
)


def _report_inputs(wildcards):
    inputs = {
        "law": "results/rebound/law.nc",
        "sensitivity": "results/rebound/sensitivity.nc",
        "robustness": "results/rebound/robustness.nc",
        "pt_convergence": "results/convergence/pt_numeric.nc",
        "pt_extremes": "results/convergence/pt_numeric_extremes.nc",
        "dc_extremes": "results/convergence/dc_extremes.nc",
        "critical_shields": "results/pt_analytic/critical_shields.nc",
        "numeric": expand("results/pt_numeric/{case}.nc", case=CASES),
        "analytic": f"results/pt_analytic/{MAIN_CASE}.nc",
        "dc": expand("results/dc/{case}.nc", case=DC_CASES),
        "dc_convergence": expand("results/convergence/dc/{knob}.nc", knob=DC_KNOBS),
        "shot_convergence": "results/convergence/impact_shots.nc",
        "figures": expand("results/figures/convergence_{name}.png",
                          name=["impact_shots", "pt_numeric", "dc"]),
        "paper_figures": expand("results/figures/fig{nn}.png", nn=PAPER_FIGURES),
    }
    if WITH_DC:
        inputs["pdf_run"] = PDF_RUN
        inputs["spin_shots"] = "results/rebound/spin_shots.nc"
    if config["verification"]["lammps"]:
        inputs["lammps"] = "results/verification/lammps.nc"
    if FLUID_TORQUE_ON:     # the study and its figure, only when switched on
        inputs["fluid_torque"] = FLUID_TORQUE_STUDY
        inputs["figures"] = inputs["figures"] + ["results/figures/study_fluid_torque.png"]
    return inputs


rule report:
    input:
        unpack(_report_inputs),
    output:
        html="results/report/index.html",
        md="results/report/index.md",
    params:
        main_case=MAIN_CASE,
        benchmarks=REPORT_BENCHMARKS,
    log:
        "logs/report.log",
    script:
        "../scripts/report.py"
