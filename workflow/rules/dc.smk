# DC simulations (paper 2.3): one job per (case, hold-up), then one dataset per case.
# A killed run resumes from its checkpoint (results/dc/<case>/M<value>.checkpoint.npz).

DC_GRID = _dc_grid()
DC_CASES = [name for name, runs in DC_GRID.items() if runs]


rule dc_run:
    input:
        kernels=DC_KERNELS,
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
        kernels=DC_KERNELS,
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
        kernels=DC_KERNELS,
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


# Study: the fluid torque (studies.fluid_torque). The first case's grid (or the study's
# subset of it) re-run with dc.fluid_torque = stokes, one job per hold-up with the grid's
# seeds, then one dataset beside the grid's own runs (the none arm, not re-run) and the
# stable numerical PT. The rules always exist; `all` and the report ask for the study only
# when studies.fluid_torque is true.
from saltpipe.config import fluid_torque_study

_TORQUE_ENTRY, _TORQUE_HOLD_UPS = fluid_torque_study(config)
FLUID_TORQUE_CASE = case_name(_TORQUE_ENTRY["St"], _TORQUE_ENTRY["Sh"])
FLUID_TORQUE_VALUES = [number_name(m) for m in _TORQUE_HOLD_UPS]
FLUID_TORQUE_ON = bool(config["studies"]["fluid_torque"]) and bool(FLUID_TORQUE_VALUES)
FLUID_TORQUE_STUDY = f"results/studies/fluid_torque/{FLUID_TORQUE_CASE}.nc"


# a DC run like dc_run's (its script, its threads), written beside the study
use rule dc_run as fluid_torque_run with:
    output:
        "results/studies/fluid_torque/{case}/M{value}.nc",
    log:
        "logs/studies/fluid_torque/{case}/M{value}.log",
    benchmark:
        bench(
            "fluid_torque_run",
            "{case}/M{value}",
            when=FLUID_TORQUE_ON,
            jobs=[{"case": FLUID_TORQUE_CASE, "value": v} for v in FLUID_TORQUE_VALUES],
        )
    wildcard_constraints:
        case=re.escape(FLUID_TORQUE_CASE),
        value=r"[0-9.e+-]+",
    params:
        config=_fluid_torque_run_config,
        checkpoint=lambda wc: f"results/studies/fluid_torque/{wc.case}/M{wc.value}.checkpoint.npz",


rule fluid_torque_study:
    input:
        none=fluid_torque_runs("none"),
        stokes=fluid_torque_runs("stokes"),
        numeric=f"results/pt_numeric/{FLUID_TORQUE_CASE}.nc",
    output:
        FLUID_TORQUE_STUDY,
    log:
        f"logs/studies/fluid_torque/{FLUID_TORQUE_CASE}.log",
    benchmark:
        bench("fluid_torque_study", when=FLUID_TORQUE_ON)
    params:
        config={"case": FLUID_TORQUE_CASE, "hold_ups": FLUID_TORQUE_VALUES},
    script:
        "../scripts/fluid_torque_study.py"
