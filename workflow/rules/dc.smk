# DC simulations (paper 2.3): one job per (case, hold-up), then one dataset per case.
# A killed run resumes from its checkpoint (results/dc/<case>/M<value>.checkpoint.npz).

DC_GRID = _dc_grid()
DC_CASES = [name for name, runs in DC_GRID.items() if runs]


rule dc_run:
    input:
        kernels=_dc_run_kernels,
    output:
        "results/dc/{case}/M{value}.nc",
    log:
        "logs/dc/{case}/M{value}.log",
    benchmark:
        bench(
            "dc_run",
            "{case}/M{value}",
            jobs=[{"case": c, "value": v} for c in DC_CASES for v in DC_GRID[c]],
        )
    wildcard_constraints:
        value=r"[0-9.e+-]+",
    threads: 1
    params:
        config=_dc_run_config,
        checkpoint=lambda wc: f"results/dc/{wc.case}/M{wc.value}.checkpoint.npz",
    script:
        "../scripts/dc_run.py"


rule dc_case:
    input:
        lambda wc: dc_runs(wc.case),
    output:
        "results/dc/{case}.nc",
    log:
        "logs/dc/{case}.log",
    benchmark:
        bench("dc_case", "{case}", jobs=[{"case": c} for c in DC_CASES])
    params:
        config=lambda wc: {"case": wc.case},
    script:
        "../scripts/dc_case.py"


# Work-precision study (the report): one job per knob, at one hold-up of the main case.
from saltpipe.config import dc_study_settings, main_case_entry

DC_KNOBS = list(config["dc_convergence"]["knobs"])


rule dc_convergence:
    input:
        kernels=dc_kernels(dc_study_settings(config)["collisions"] == "binary"),
    output:
        "results/convergence/dc/{knob}.nc",
    log:
        "logs/convergence/dc/{knob}.log",
    benchmark:
        bench("dc_convergence", "{knob}", jobs=[{"knob": k} for k in DC_KNOBS])
    wildcard_constraints:
        knob="|".join(DC_KNOBS),
    threads: 1
    params:
        config={
            "case": {k: config["figures"]["main_case"][k] for k in ("St", "Sh")},
            "dc": dc_study_settings(config),
            "defaults": dc_settings(config, main_case_entry(config)),
            **section("dc_convergence", "contact", "bed"),
        },
    script:
        "../scripts/dc_convergence.py"


rule dc_extremes:
    input:
        kernels=dc_kernels(config["dc"]["collisions"] == "binary"),
    output:
        "results/convergence/dc_extremes.nc",
    log:
        "logs/convergence/dc_extremes.log",
    benchmark:
        bench("dc_extremes")
    threads: 1
    params:
        config=section("dc", "dc_extremes", "contact", "bed"),
    script:
        "../scripts/dc_extremes.py"


# The switch studies (studies.fluid_torque, random_bed, collisions; saltpipe.config.
# SWITCH_STUDIES): the main case's grid (or the study's part of it) re-run with one dc key
# switched, one job per hold-up with the grid's seeds, then one dataset beside the grid's
# own runs (the baseline arm, not re-run) and the stable numerical PT. The rules always
# exist; `all` and the report ask for a study only when studies.<name>.run is true.
# (SWITCH and SWITCH_ON: common.smk)


# a DC run like dc_run's (its script, its threads), written beside the study
use rule dc_run as study_run with:
    input:
        kernels=_study_run_kernels,
    output:
        "results/studies/{study}/{case}/M{value}.nc",
    log:
        "logs/studies/{study}/{case}/M{value}.log",
    benchmark:
        bench(
            "study_run",
            "{study}/{case}/M{value}",
            when=bool(SWITCH_ON),
            jobs=[
                {"study": s, "case": SWITCH[s].case, "value": number_name(m)}
                for s in SWITCH_ON
                for m in SWITCH[s].hold_ups
            ],
        )
    wildcard_constraints:
        study="|".join(SWITCH_STUDIES),
        value=r"[0-9.e+-]+",
    params:
        config=_switch_run_config,
        checkpoint=lambda wc: f"results/studies/{wc.study}/{wc.case}/M{wc.value}.checkpoint.npz",


rule switch_study:
    input:
        unpack(_switch_study_inputs),
    output:
        "results/studies/{study}/{case}.nc",
    log:
        "logs/studies/{study}/{case}.log",
    benchmark:
        bench(
            "switch_study",
            "{study}/{case}",
            when=bool(SWITCH_ON),
            jobs=[{"study": s, "case": SWITCH[s].case} for s in SWITCH_ON],
        )
    wildcard_constraints:
        study="|".join(SWITCH_STUDIES),
    params:
        config=lambda wc: {
            "study": wc.study,
            "case": wc.case,
            "hold_ups": [number_name(m) for m in SWITCH[wc.study].hold_ups],
        },
    script:
        "../scripts/switch_study.py"
