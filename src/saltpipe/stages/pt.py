"""The stages of the periodic-trajectory models (workflow/rules/pt.smk): the analytical and
the numerical families of a case, Sh_c(St), figure 12's trajectory, stability, the
law-uncertainty study, the numerical PT's extreme cases and its work-precision study (whose
rule is in workflow/rules/figures.smk, beside its figure)."""
from __future__ import annotations

import time
from dataclasses import replace

import numpy as np

from .. import io
from ..config import make_case, numeric_options, paper_rebound_law
from .common import law_range, log, progress_log, pt_rebound_law


def pt_analytic(section: dict, output, law_path=None) -> int:
    """The analytical PT family of one case: section = {"case": entry, "rebound": ...}.

    Returns the family's status. Below the transport threshold the file holds an empty
    family whose status attribute says why, and one warning is logged.
    """
    from ..pt import analytic

    case = make_case(section["case"], {})
    law = pt_rebound_law(section, law_path)
    start = time.perf_counter()
    family = analytic.analytic_family(case.flow, law, case.analytic)
    elapsed = time.perf_counter() - start
    if family.status == analytic.STATUS_CONVERGED:
        s = family.scalars
        log.info("%s: %d members, w in [%.6g, %.6g], fold M = %.6g at w = %.6g (%.3f s)",
                 case.name, len(family.members["rebound_vy"]), s["rebound_vy_min"],
                 s["rebound_vy_max"], s["fold_hold_up"], s["fold_rebound_vy"], elapsed)
    else:
        log.warning("%s: %s", case.name, family.message)
    family.scalars["shields_over_critical_analytic"] = (
        case.flow.Sh / family.scalars["critical_shields"])
    io.write_netcdf(io.analytic_family_dataset(family, section), output, kind="pt_analytic")
    return family.status


def critical_shields_St(cs: dict) -> np.ndarray:
    """The St grid of Sh_c(St) (figure 13b) of a critical_shields section."""
    return np.geomspace(cs["St_min"], cs["St_max"], cs["count"])


def critical_shields(section: dict, output, law_path=None) -> None:
    """Sh_c(St) and the curves S(0)(w) of figure 13: section = {"critical_shields", "rebound"}."""
    from ..pt import analytic

    cs = section["critical_shields"]
    law = pt_rebound_law(section, law_path)
    St = critical_shields_St(cs)
    w = np.geomspace(cs["curves_rebound_vy_min"], cs["curves_rebound_vy_max"], cs["curves_samples"])
    table = analytic.critical_shields_table(St, law, cs["curves_St"], w)
    failed = int(np.count_nonzero(table["status"]))
    if failed:
        log.warning("critical Shields number not found for %d of %d St values", failed, St.size)
    io.write_netcdf(io.critical_shields_dataset(table, section), output, kind="critical_shields")


def pt_trajectory(section: dict, output, law_path=None) -> None:
    """The trajectory of figure 12: section = {"trajectory", "rebound"}."""
    from ..pt import analytic

    tr = section["trajectory"]
    traj = analytic.trajectory(float(tr["rebound_vy"]), float(tr["St"]), pt_rebound_law(section, law_path),
                               int(tr["samples"]))
    if not np.all(np.isfinite(traj["x"])):
        raise ValueError(f"trajectory: the rebound laws admit no trajectory with "
                         f"w = {tr['rebound_vy']:g} at St = {tr['St']:g}")
    io.write_netcdf(io.trajectory_dataset(traj, float(tr["St"]), section), output,
                    kind="pt_trajectory")


def pt_numeric(section: dict, output, law_path=None) -> int:
    """The numerical PT family of one case, its stability, the 1/(1 - c) cap sensitivity
    and the profiles at the configured hold-ups: section = {"case": entry, "rebound"}."""
    from ..pt import numeric
    from ..pt.analytic import critical_shields

    case = make_case(section["case"], {})
    law = pt_rebound_law(section, law_path)
    options = case.numeric()
    settings = case.config["pt_numeric"]
    heights = np.linspace(0.0, 1.0, int(settings["profile_heights"]))
    def progress_of(what):
        """A progress callback that logs at most every 5 s, and at the end."""
        last = [time.perf_counter()]

        def progress(done, total, member):
            if time.perf_counter() - last[0] > 5 or done == total:
                last[0] = time.perf_counter()
                log.info("%s: %s %d/%d (w = %.4g: %s)", case.name, what, done, total,
                         member.w, member.message)
        return progress

    family = numeric.numeric_family(case.flow, law, options, progress_of("members"))
    # (Sh over both thresholds of the law used: the numerical PT's, and the analytical's)
    analytic_threshold = critical_shields(case.flow.St, law).critical_shields
    family.scalars.update(analytic_critical_shields=analytic_threshold,
                          shields_over_critical=case.flow.Sh / family.scalars["critical_shields"],
                          shields_over_critical_analytic=case.flow.Sh / analytic_threshold)
    stability, cap, by_member, at_hold_up = None, None, [], []
    if family.status == numeric.STATUS_CONVERGED:
        start = time.perf_counter()
        stability = numeric.family_stability(family, options, progress_of("stability"))
        stability["wall_time"] = time.perf_counter() - start
        cap = numeric.cap_sensitivity(family, options)
        by_member = [numeric.profiles(m, case.flow, heights) if m.converged else None
                     for m in family.members]
        for target in settings["profile_hold_ups"]:
            m = numeric.member_at_hold_up(family, float(target), options)
            if m is None or not m.converged:
                log.warning("%s: no stable member with M = %g (M_max = %.4g)", case.name,
                            target, family.scalars["fold_hold_up"])
                continue
            at_hold_up.append((numeric.member_quantities(m, case.flow),
                               numeric.profiles(m, case.flow, heights)))
        failed = sum(1 for m in family.members if not m.converged)
        s = family.scalars
        log.info("%s: %d members (%d failed), fold M = %.6g at w = %.6g, stability changes at "
                 "w = %.6g; %.1f s + %.1f s", case.name, len(family.members), failed,
                 s["fold_hold_up"], s["fold_rebound_vy"], stability["stability_boundary_rebound_vy"],
                 family.wall_time, stability["wall_time"])
    else:
        log.warning("%s: %s", case.name, family.message)
    io.write_netcdf(io.numeric_family_dataset(family, numeric.family_quantities(family), stability,
                                              cap, by_member, at_hold_up, heights, section), output,
                    kind="pt_numeric")
    return family.status


#: points of the M grid on which the law-uncertainty study compares the stable branch's Q,
#: spaced in log M over the three decades below the least M_max of its laws (figure 3's span)
LAW_BAND_POINTS, LAW_BAND_DECADES = 41, 3.0


def law_uncertainty(section: dict, law_path, output) -> None:
    """The rebound law's statistical uncertainty through the PT of one case
    (results/studies/law_uncertainty/<case>.nc): section = {"case": entry, "rebound",
    "critical_shields", "studies": {"law_uncertainty": {"samples": K}}}. The case's
    numerical PT family (at its pt_numeric settings, without the stability and cap checks)
    and the analytical Sh_c on the St grid of critical_shields, for the first K bootstrap
    samples of the fitted law in law_path, for the fitted law and for the paper's."""
    from ..pt import law_uncertainty as study

    case = make_case(section["case"], {})
    count = int(section["studies"]["law_uncertainty"]["samples"])
    fits = io.read_pipeline_file(law_path, "rebound_law")
    laws = [io.rebound_law_from_dataset(fits, sample=k) for k in range(count)]
    # (sorted, once each: a CF coordinate is strictly monotonic)
    hold_ups = sorted({float(m) for m in case.config["pt_numeric"]["profile_hold_ups"]})
    St = critical_shields_St(section["critical_shields"])
    options = case.numeric()

    def solve(law):
        return study.law_solution(case.flow, law, options, hold_ups, St)

    references = {"fitted": solve(io.rebound_law_from_dataset(fits)),
                  "paper": solve(paper_rebound_law(section))}
    progress = progress_log(f"{case.name}: rebound-law samples")
    samples = []
    for k, law in enumerate(laws):
        samples.append(solve(law))
        progress(k + 1, count)
    # (up to the least M_max of all the laws, so that every family reaches the whole grid)
    tops = [s["fold_hold_up"] for s in (*samples, *references.values())]
    top = float(np.nanmin(tops)) if np.any(np.isfinite(tops)) else np.nan
    band = (np.geomspace(top * 10 ** -LAW_BAND_DECADES, top, LAW_BAND_POINTS) if np.isfinite(top)
            else np.empty(0))
    for solution in (*samples, *references.values()):
        solution["branch_flux"] = study.branch_flux(solution, band)
    ds = io.law_uncertainty_dataset(samples, references,
                                    [[law.a, law.b, law.a_y, law.b_y] for law in laws], hold_ups,
                                    band, St, (case.flow.St, case.flow.Sh), section)
    failed = ds.attrs["samples_failed"]
    if failed:
        log.warning("%s: the PT family failed for %d of %d rebound-law samples (status)",
                    case.name, failed, count)
    log.info("%s: M_max %.5g (fitted), %.5g (paper), samples %.5g +- %.2g (95 %%: %.5g to %.5g); "
             "Sh_c St^2 at St = %g: %.5g (fitted), %.5g (paper), samples +- %.2g; %.1f s per sample",
             case.name, float(ds["fitted_fold_hold_up"]), float(ds["paper_fold_hold_up"]),
             float(ds["fold_hold_up"].mean()), float(ds["fold_hold_up_std"]),
             float(ds["fold_hold_up_q025"]), float(ds["fold_hold_up_q975"]), case.flow.St,
             float(ds["fitted_case_critical_shields"]) * case.flow.St ** 2,
             float(ds["paper_case_critical_shields"]) * case.flow.St ** 2,
             float(ds["case_critical_shields_std"]) * case.flow.St ** 2,
             float(ds["wall_time"].mean()) if count else np.nan)
    io.write_netcdf(ds, output, kind="law_uncertainty")


def stability(section: dict, analytic_path, numeric_path, output, dc_path=None) -> None:
    """Both PT families of one case, labelled stable or unstable, with the stability
    boundaries of both models side by side, whether each member's impact lies in the
    rebound law's calibrated range (law_range, when the section holds impact_shots and
    impact_shots_sensitivity), and (given the case's DC dataset) where each DC run sits
    relative to them (results/stability/<case>.nc)."""
    analytic_ds = io.read_pipeline_file(analytic_path, "pt_analytic")
    numeric_ds = io.read_pipeline_file(numeric_path, "pt_numeric")
    calibrated = law_range(section) if "impact_shots" in section else None
    ds = io.stability_dataset(analytic_ds, numeric_ds, section, calibrated)
    if dc_path is not None:
        ds = io.dc_stability_variables(ds, io.read_pipeline_file(dc_path, "dc_case"))
    log.info("stability boundary: analytic w = %.6g (M = %.6g), numeric w = %.6g (M = %.6g)",
             float(ds["analytic_boundary_rebound_vy"]), float(ds["analytic_boundary_hold_up"]),
             float(ds["numeric_boundary_rebound_vy"]), float(ds["numeric_boundary_hold_up"]))
    io.write_netcdf(ds, output, kind="stability")


def pt_convergence(section: dict, output, law_path=None) -> None:
    """Work-precision data of the numerical PT for the main case: section = {"case",
    "rebound", "pt_convergence"}."""
    from ..pt import numeric

    case = make_case(section["case"], {})
    law = pt_rebound_law(section, law_path)
    conv = section["pt_convergence"]
    options = case.numeric()
    family = numeric.numeric_family(case.flow, law, replace(options, members=9))
    if family.status != numeric.STATUS_CONVERGED:
        raise RuntimeError(f"{case.name}: {family.message}")
    s = family.scalars
    w_stable = s["fold_rebound_vy"] + 0.5 * (s["rebound_vy_max"] - s["fold_rebound_vy"])
    study = numeric.convergence_study(case.flow, law, options, conv["tolerances"],
                                      conv["initial_nodes"], conv["shooting_rtols"],
                                      w_stable, s["fold_rebound_vy"],
                                      progress_log(f"{case.name}: PT convergence settings"))
    defaults = {"tolerance": options.tolerance, "initial_nodes": options.initial_nodes,
                "shooting_rtol": options.shooting_rtol}
    io.write_netcdf(io.pt_convergence_dataset(study, defaults, section), output,
                    kind="pt_convergence")


def pt_extremes(section: dict, output, law_path=None) -> None:
    """The numerical PT near its threshold and far above it, across St: section =
    {"rebound", "pt_numeric", "pt_extremes"}."""
    from ..pt import numeric

    law = pt_rebound_law(section, law_path)
    ext = section["pt_extremes"]

    options = numeric_options(section["pt_numeric"])
    rows = numeric.extreme_cases(law, options, ext["St"], ext["shields_factors"],
                                 float(ext["near_threshold"]), progress_log("PT extreme cases"))
    for r in rows:
        log.info("extreme: St = %g, Sh = %.4g x Sh_c: %s (%.1f s)", r["St"], r["shields_factor"],
                 r["outcome"], r["wall_time"])
    io.write_netcdf(io.pt_extremes_dataset(rows, section), output, kind="pt_extremes")
