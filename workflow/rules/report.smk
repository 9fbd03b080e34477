# The accuracy, cost and robustness report: built from the outputs and benchmark files only.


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
    # the captions of the figures it shows (figures.smk): a caption's change rebuilds it
    inputs["captions"] = [
        caption(Path(f).stem) for f in inputs["figures"] + inputs["paper_figures"]
    ]
    return inputs


rule report:
    input:
        unpack(_report_inputs),
    output:
        html=report(
            "results/report/index.html",
            caption=caption("accuracy_report"),
            category="accuracy report",
        ),
        md="results/report/index.md",
    params:
        main_case=MAIN_CASE,
        # every job's benchmark file, as the rules name them with bench() (common.smk);
        # a function, so that it is read once every rule file is
        benchmarks=lambda wildcards: benchmark_files(),
        benchmark_logs=lambda wildcards: benchmark_logs(),
    log:
        "logs/report.log",
    script:
        "../scripts/report.py"
