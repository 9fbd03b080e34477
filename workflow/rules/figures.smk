# Figures of the paper, each from the datasets it draws and nothing else.


FIG14_CASES = [case_name(c["St"], c["Sh"]) for c in config["figures"]["fig14_cases"]]
# figures draw the DC runs when asked to and the main case has a DC grid
WITH_DC = bool(config["figures"]["with_dc"]) and MAIN_CASE in DC_CASES


PT_FLUX_FIGURES = ["03", "04", "05", "06"]  # rule fig_pt_main: both PT models and DC
PT_PROFILE_FIGURES = ["07", "08"]  # rule fig_pt_profiles: numerical PT profiles
PT_MAIN_FIGURES = PT_FLUX_FIGURES + PT_PROFILE_FIGURES
DC_PDF_FIGURES = ["09", "10", "11"]  # rule fig_dc_pdf
#: the paper's figures this config draws (`all` and the report): 9-11 only with DC
PAPER_FIGURES = ["02", *PT_MAIN_FIGURES, *(DC_PDF_FIGURES if WITH_DC else []), "12", "13", "14"]


rule fig02:
    input:
        unpack(_with_dc(spin="results/rebound/spin_shots.nc")),
        law=rules.rebound_law.output[0],
    output:
        figure_files("fig02"),
    log:
        "logs/figures/fig02.log",
    benchmark:
        bench("fig02")
    params:
        dpi=config["figures"]["dpi"],
    script:
        "../scripts/fig02.py"


rule fig12:
    input:
        trajectory=rules.pt_trajectory.output[0],
    output:
        figure_files("fig12"),
    log:
        "logs/figures/fig12.log",
    benchmark:
        bench("fig12")
    params:
        dpi=config["figures"]["dpi"],
    script:
        "../scripts/fig12.py"


rule fig13:
    input:
        unpack(_with_law_uncertainty),
        table=rules.critical_shields.output[0],
    output:
        figure_files("fig13"),
    log:
        "logs/figures/fig13.log",
    benchmark:
        bench("fig13")
    params:
        dpi=config["figures"]["dpi"],
    script:
        "../scripts/fig13.py"


# Figures drawn from the same datasets are one job each (a job's start-up costs more than
# drawing a figure): a figure target still schedules only the datasets it draws.
rule fig_pt_main:
    input:
        unpack(_with_dc(dc=f"results/dc/{MAIN_CASE}.nc")),
        unpack(_with_law_uncertainty),
        analytic=f"results/pt_analytic/{MAIN_CASE}.nc",
        numeric=f"results/pt_numeric/{MAIN_CASE}.nc",
    output:
        figure_files(*[f"fig{nn}" for nn in PT_FLUX_FIGURES]),
    log:
        "logs/figures/fig_pt_main.log",
    benchmark:
        bench("fig_pt_main")
    params:
        dpi=config["figures"]["dpi"],
        figures=PT_FLUX_FIGURES,
    script:
        "../scripts/fig_pt_main.py"


rule fig_pt_profiles:
    input:
        unpack(_with_dc(dc=f"results/dc/{MAIN_CASE}.nc")),
        numeric=f"results/pt_numeric/{MAIN_CASE}.nc",
    output:
        figure_files(*[f"fig{nn}" for nn in PT_PROFILE_FIGURES]),
    log:
        "logs/figures/fig_pt_profiles.log",
    benchmark:
        bench("fig_pt_profiles")
    params:
        dpi=config["figures"]["dpi"],
        figures=PT_PROFILE_FIGURES,
    script:
        "../scripts/fig_pt_profiles.py"


rule fig_dc_pdf:
    input:
        run=pdf_run,
        numeric=f"results/pt_numeric/{MAIN_CASE}.nc",
    output:
        figure_files(*[f"fig{nn}" for nn in DC_PDF_FIGURES]),
    log:
        "logs/figures/fig_dc_pdf.log",
    benchmark:
        bench("fig_dc_pdf", when=WITH_DC)
    params:
        dpi=config["figures"]["dpi"],
        figures=DC_PDF_FIGURES,
    script:
        "../scripts/fig_dc_pdf.py"


rule fig14:
    input:
        unpack(_with_dc(dc=[f"results/dc/{c}.nc" for c in FIG14_CASES if c in DC_CASES])),
        numeric=expand("results/pt_numeric/{case}.nc", case=FIG14_CASES),
        analytic=expand("results/pt_analytic/{case}.nc", case=FIG14_CASES),
    output:
        figure_files("fig14"),
    log:
        "logs/figures/fig14.log",
    benchmark:
        bench("fig14")
    params:
        dpi=config["figures"]["dpi"],
    script:
        "../scripts/fig14.py"


rule pt_convergence:
    input:
        unpack(rebound_law_input),
    output:
        "results/convergence/pt_numeric.nc",
    log:
        "logs/convergence/pt_numeric.log",
    benchmark:
        bench("pt_convergence")
    params:
        config={
            "case": next(c.config for c in cases(config) if c.name == MAIN_CASE),
            **section("rebound", "pt_convergence"),
        },
    script:
        "../scripts/pt_convergence.py"


rule fig_pt_convergence:
    input:
        rules.pt_convergence.output[0],
    output:
        figure_files("convergence_pt_numeric"),
    log:
        "logs/figures/convergence_pt_numeric.log",
    benchmark:
        bench("fig_pt_convergence")
    params:
        dpi=config["figures"]["dpi"],
    script:
        "../scripts/fig_pt_convergence.py"


rule fig_dc_convergence:
    input:
        expand("results/convergence/dc/{knob}.nc", knob=DC_KNOBS),
    output:
        figure_files("convergence_dc"),
    log:
        "logs/figures/convergence_dc.log",
    benchmark:
        bench("fig_dc_convergence")
    params:
        dpi=config["figures"]["dpi"],
    script:
        "../scripts/fig_dc_convergence.py"


rule fig_shot_convergence:
    input:
        rules.shot_convergence.output[0],
    output:
        figure_files("convergence_impact_shots"),
    log:
        "logs/figures/convergence_impact_shots.log",
    benchmark:
        bench("fig_shot_convergence")
    params:
        dpi=config["figures"]["dpi"],
    script:
        "../scripts/fig_shot_convergence.py"


# the switch studies' figures (dc.smk), one rule each: a figure's caption and report
# entry are its own
rule fig_study_fluid_torque:
    input:
        study=f"results/studies/fluid_torque/{SWITCH['fluid_torque'].case}.nc",
    output:
        figure_files("study_fluid_torque"),
    log:
        "logs/figures/study_fluid_torque.log",
    benchmark:
        bench("fig_study_fluid_torque", when="fluid_torque" in SWITCH_ON)
    params:
        dpi=config["figures"]["dpi"],
    script:
        "../scripts/fig_study_fluid_torque.py"


use rule fig_study_fluid_torque as fig_study_random_bed with:
    input:
        study=f"results/studies/random_bed/{SWITCH['random_bed'].case}.nc",
    output:
        figure_files("study_random_bed"),
    log:
        "logs/figures/study_random_bed.log",
    benchmark:
        bench("fig_study_random_bed", when="random_bed" in SWITCH_ON)


use rule fig_study_fluid_torque as fig_study_collisions with:
    input:
        study=f"results/studies/collisions/{SWITCH['collisions'].case}.nc",
    output:
        figure_files("study_collisions"),
    log:
        "logs/figures/study_collisions.log",
    benchmark:
        bench("fig_study_collisions", when="collisions" in SWITCH_ON)


rule fig_study_threshold:
    input:
        study=THRESHOLD_STUDY,
    output:
        figure_files("study_threshold"),
    log:
        "logs/figures/study_threshold.log",
    benchmark:
        bench("fig_study_threshold", when=THRESHOLD_ON)
    params:
        dpi=config["figures"]["dpi"],
    script:
        "../scripts/fig_study_threshold.py"


rule fig_study_law_uncertainty:
    input:
        study=LAW_UNCERTAINTY_STUDY,
    output:
        figure_files("study_law_uncertainty"),
    log:
        "logs/figures/study_law_uncertainty.log",
    benchmark:
        bench("fig_study_law_uncertainty", when=LAW_UNCERTAINTY_ON)
    params:
        dpi=config["figures"]["dpi"],
    script:
        "../scripts/fig_study_law_uncertainty.py"
