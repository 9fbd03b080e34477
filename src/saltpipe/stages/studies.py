"""The stages of the studies beyond one case's runs: the sweep as one result
(workflow/rules/sweep.smk); the switch studies, the threshold study's bisection and
dataset, and the DC work-precision and extreme runs (workflow/rules/dc.smk)."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .. import io
from ..config import case_name, contact_law, dc_options
from .common import dc_bed, law_range, log


def sweep(section: dict, analytic_paths: dict, numeric_paths: dict, dc_paths: dict, output) -> None:
    """The sweep as one result (results/sweep.nc; io.sweep_dataset): section = {"cases":
    [{"St", "Sh", "Sh_over_critical"}], "impact_shots", "impact_shots_sensitivity"}; the
    paths by case name (dc_paths only for the cases with a DC grid)."""
    cases = []
    for entry in section["cases"]:
        name = case_name(entry["St"], entry["Sh"])
        cases.append({**entry,
                      "analytic": io.read_pipeline_file(analytic_paths[name], "pt_analytic"),
                      "numeric": io.read_pipeline_file(numeric_paths[name], "pt_numeric"),
                      "dc": (io.read_pipeline_file(dc_paths[name], "dc_case") if name in dc_paths
                             else None)})
    ds = io.sweep_dataset(cases, law_range(section), section)
    for k, name in enumerate(ds["case"].values):
        log.info("%s: Sh/Sh_c %.3g, Q/M at M -> 0: DC %.4g +- %.2g, PT %.4g, (C7) %.4g, beta %.3g",
                 name, float(ds["shields_over_critical"].values[k]),
                 float(ds["dc_flux_per_hold_up"].values[k]), float(ds["dc_flux_per_hold_up_err"].values[k]),
                 float(ds["flux_per_hold_up_stable_end"].values[k]),
                 float(ds["flux_per_hold_up_c7"].values[k]), float(ds["beta_c5"].values[k]))
    io.write_netcdf(ds, output, kind="sweep")


def switch_study(section: dict, baseline_paths, switched_paths, numeric_path, output) -> None:
    """A switch study of one case (results/studies/<study>/<case>.nc, section = {"study",
    "case", "hold_ups"}): the case's own grid runs (results/dc/<case>/M*.nc), the same runs
    with one DC setting switched (results/studies/<study>/<case>/M*.nc, made by study_run),
    and the stable numerical PT (results/pt_numeric/<case>.nc)."""
    from ..config import SWITCH_STUDIES

    study = SWITCH_STUDIES[section["study"]]
    baseline = [io.read_pipeline_file(p, "dc_run") for p in baseline_paths]
    switched = [io.read_pipeline_file(p, "dc_run") for p in switched_paths]
    label = study.label or (baseline[0].attrs.get(study.key, study.baseline[0]) if baseline
                            else study.baseline[0])
    ds = io.switch_study_dataset(study.name, study.key, {label: baseline, study.value: switched},
                                 io.read_pipeline_file(numeric_path, "pt_numeric"), section)
    # (what the switched runs changed: the key, and a study's numerics such as grid_height)
    ds.attrs["switched_settings"] = ", ".join(
        f"dc.{k} = {v}" for k, v in section.get("switched", {study.key: study.value}).items())
    for k, m in enumerate(ds["hold_up_target"].values):
        row = ds.isel(hold_up_target=k)
        log.info("%s, M = %g: Q %.4g -> %.4g +- %.2g (PT %.4g), H %.3g -> %.3g (PT %.3g), "
                 "L %.4g -> %.4g (PT %.4g)", study.name, m, *row["flux"].values,
                 float(row["flux_change_err"]), float(row["pt_stable_flux"]),
                 *row["jump_height"].values, float(row["pt_stable_jump_height"]),
                 *row["jump_length"].values, float(row["pt_stable_jump_length"]))
    io.write_netcdf(ds, output, kind="switch_study")


def threshold_initial(section: dict) -> dict:
    """The threshold study's state before its first step (dc.threshold.initial_state) of
    section = {"threshold": studies.threshold with deposition_fraction}."""
    from ..dc import threshold

    study = section["threshold"]
    return threshold.initial_state(study["bracket"], study["tolerance"], study["seeds"],
                                   study["max_seeds"], study["max_steps"],
                                   study["deposition_fraction"])


def _read_state(path) -> dict:
    """A threshold step's state (step<k>.json), checked (io.read_pipeline_json)."""
    return io.read_pipeline_json(path, "a threshold study's state after a step (step<k>.json "
                                 "of rule threshold_step)", needs=("step", "bracket", "done"))


def threshold_step(section: dict, state_path, run_paths, output) -> dict:
    """One step of the threshold study's bisection (results/studies/threshold/<case>/
    step<k>.json): the state after step k-1 (state_path; None: the initial state of
    section = {"case", "threshold": studies.threshold with deposition_fraction}), the
    frozen fractions of the runs it asked for (run_paths, replicates in order), the
    decision and the state after (dc.threshold.bisection_after), written as JSON."""
    import json

    from ..dc import threshold

    state = threshold_initial(section) if state_path is None else _read_state(state_path)
    asked = threshold.runs_of(state)
    runs = [io.read_pipeline_file(p, "dc_run") for p in run_paths]
    got = [float(r["hold_up_target"]) for r in runs]
    if got != [m for m, _ in asked]:
        raise ValueError(f"threshold step {state['step'] + 1}: runs at M = {got}, the state "
                         f"asks for {asked}")
    after = threshold.bisection_after(state, [float(r["frozen_fraction"]) for r in runs])
    last = after["history"][-1]
    log.info("threshold step %d: M = %g, %d seeds, frozen fraction %.4g +- %.2g against %g: %s; "
             "bracket [%g, %g]; %s", last["step"], last["midpoint"], last["seeds"],
             last["frozen_fraction_mean"], last["frozen_fraction_err"],
             after["deposition_fraction"], last["decision"], *after["bracket"],
             after["outcome"] if after["done"] else
             f"next M = {after['next']['midpoint']:g} with {after['next']['seeds']} seeds")
    io.write_text_atomic(output, json.dumps(after, indent=1) + "\n")
    return after


def threshold_study(section: dict, step_paths, run_paths, grid_path, numeric_path, output) -> None:
    """The threshold study of one case (results/studies/threshold/<case>.nc): the last
    bisection state (the last of step_paths; none: the initial state, already converged),
    every run made (run_paths), M_c from the final bracket, the M of the largest flux by
    a quadratic fit through the seed-mean Q(M) of the study's and the grid's runs
    (grid_path: results/dc/<case>.nc, or None) around the largest, and the PT fold
    (numeric_path)."""
    from ..dc import threshold

    state = _read_state(step_paths[-1]) if step_paths else threshold_initial(section)
    runs = [io.read_pipeline_file(p, "dc_run") for p in run_paths]
    grid = io.read_pipeline_file(grid_path, "dc_case") if grid_path else None
    numeric = io.read_pipeline_file(numeric_path, "pt_numeric") if numeric_path else None
    table = {name: [float(r[name]) for r in runs]
             for name in ("hold_up_target", "flux", "flux_err", "frozen_fraction", "deposition")}
    table["from_grid"] = [0.0] * len(runs)
    if grid is not None:     # (a grid run at a midpoint is the study's replicate 0 again)
        keep = [k for k, m in enumerate(grid["hold_up_target"].values)
                if float(m) not in table["hold_up_target"]]
        for name in table:
            table[name] += ([1.0] * len(keep) if name == "from_grid"
                            else [float(grid[name].values[k]) for k in keep])
    M = table["hold_up_target"]
    hold_up, flux, flux_err, count = threshold.seed_means(M, table["flux"], table["flux_err"])
    _, frozen, frozen_err, _ = threshold.seed_means(M, table["frozen_fraction"], np.zeros(len(M)))
    _, deposition, _, _ = threshold.seed_means(M, table["deposition"], np.zeros(len(M)))
    _, from_grid, _, _ = threshold.seed_means(M, table["from_grid"], np.zeros(len(M)))
    points = {"hold_up": hold_up, "flux": flux, "flux_err": flux_err, "runs": count,
              "frozen_fraction": frozen, "frozen_fraction_err": frozen_err,
              "deposition": deposition, "from_grid": from_grid}
    fit = threshold.quadratic_maximum(hold_up, flux, flux_err)
    m_c = threshold.critical_hold_up(*state["bracket"])
    ds = io.threshold_study_dataset(state, runs, grid, numeric, points, fit, m_c, section)
    log.info("threshold study %s: %s after %d steps, %d runs; M_c = %.4g +- %.2g; largest Q at "
             "M = %.4g +- %.2g (%s); PT fold M_max = %.4g", section["case"], state["outcome"],
             state["step"], len(runs), *m_c, fit["hold_up"], fit["hold_up_err"], fit["status"],
             float(ds["pt_fold_hold_up"]))
    io.write_netcdf(ds, output, kind="threshold_study")


def dc_convergence(section: dict, knob: str, output) -> None:
    """Work-precision runs of one DC knob (results/convergence/dc/<knob>.nc): section =
    {"case": {St, Sh}, "dc": resolved study settings, "defaults": the main case's own DC
    settings (the defaults marked), "dc_convergence", "contact", "bed"}."""
    from ..dc import convergence

    St, Sh = float(section["case"]["St"]), float(section["case"]["Sh"])
    study = section["dc_convergence"]
    base = dc_options(section["dc"])

    def progress(label, done, total, row):
        log.info("%s: seed %d/%d: Q = %.4g, H = %.3g, L = %.4g, %.2f s", label, done, total,
                 row["flux"], row["jump_height"], row["jump_length"], row["wall_time"])

    result = convergence.knob_study(St, Sh, float(study["hold_up"]), base, dc_bed(section),
                                    contact_law(section), knob, study["knobs"][knob],
                                    int(study["seeds"]), int(study["seed"]), progress)
    default = (1.0 if knob == "seeds"   # (each run of a case's M grid is one seed)
               else float(section["defaults"].get(knob, float("nan"))))
    io.write_netcdf(io.dc_convergence_dataset(result, knob, default, St, Sh,
                                              float(study["hold_up"]), section), output,
                    kind="dc_convergence")


def dc_extremes(section: dict, output) -> None:
    """DC runs in stiff and extreme cases (results/convergence/dc_extremes.nc): section =
    {"dc": top-level settings, "dc_extremes", "contact", "bed"}. A run that fails or does
    not become steady is a row with its status, not a crash."""
    from ..dc.run import STATUS_FLAGS, simulate

    ext = section["dc_extremes"]
    opts = dc_options({**section["dc"], **{k: ext[k] for k in ("domain_length", "averaging_time",
                                                                "max_time")}})
    rows = []
    for i, case in enumerate(ext["runs"]):
        contact = contact_law(section, **({"k_n": case["k_n"]} if "k_n" in case else {}))
        result = simulate(float(case["St"]), float(case["Sh"]), float(case["hold_up"]), opts,
                          dc_bed(section), contact, int(ext["seed"]) + i)
        s, m = result.scalars, result.meta
        rows.append({"label": case["label"], "St": float(case["St"]), "Sh": float(case["Sh"]),
                     "hold_up_target": float(case["hold_up"]), "k_n": contact.k_n,
                     "status": m["status"], "outcome": STATUS_FLAGS[m["status"]],
                     **{k: s[k] for k in ("n_particles", "flux", "flux_err", "frozen_fraction",
                                          "deposition", "momentum_balance_residual",
                                          "momentum_balance_residual_err", "particle_stress_bed")},
                     **{k: m[k] for k in ("wall_time", "contact_steps", "stalls", "end_time")}})
        log.info("extreme DC: %s: %s, Q = %.4g, frozen %.3g, %.1f s", case["label"],
                 STATUS_FLAGS[m["status"]], s["flux"], s["frozen_fraction"], m["wall_time"])
    io.write_netcdf(io.dc_extremes_dataset(rows, section), output, kind="dc_extremes")
