"""The stages of the impact shots and the rebound law (workflow/rules/rebound.smk) and
their LAMMPS cross-check (workflow/rules/verification.smk)."""
from __future__ import annotations

import time

import numpy as np

from .. import io
from ..config import contact_law, paper_rebound_law, shot_options
from .common import bed, log


#: impact angles (degrees) at which law.nc and spin_shots.nc store the laws' curves
CURVE_ANGLES = np.geomspace(0.5, 90.0, 300)


def _law_curves(fitted: dict, paper) -> dict:
    """The fitted law (a fit's dict of coefficients) and the paper's at CURVE_ANGLES."""
    from ..params import ReboundLaw
    from ..rebound import law_curves

    law = ReboundLaw(a=fitted["a"], b=fitted["b"], a_y=fitted["a_y"],
                     b_y=fitted["a_y"] - fitted["a"] + fitted["b"], source="fitted")
    mine, theirs = law_curves(law, CURVE_ANGLES), law_curves(paper, CURVE_ANGLES)
    return {"angle": CURVE_ANGLES, "e": mine["e"], "e_y": mine["e_y"],
            "paper_e": theirs["e"], "paper_e_y": theirs["e_y"]}


def impact_shots(section: dict, output) -> None:
    """The impact-shot campaign of figure 2: section = {"contact", "bed", "impact_shots"}."""
    from ..dem.shots import campaign, intercept_level, time_step

    shots = section["impact_shots"]
    law, opts, the_bed = contact_law(section), shot_options(section), bed(section)

    def progress(done, total, shot_set):
        log.info("impact shots: angle %g deg done (%d/%d), %d shots in %.2f s",
                 shot_set.angle, done, total, shot_set.status.size, shot_set.wall_time)

    spin = float(shots.get("incoming_spin", 0.0))
    sets = campaign(the_bed, law, opts, float(shots["speed"]), shots["angles"],
                    int(shots["shots_per_angle"]), int(shots["seed"]), progress,
                    incoming_spin=spin)
    failed = sum(int(np.count_nonzero(s.status)) for s in sets)
    if failed:
        log.warning("impact shots: %d shots ended without a rebound (see shot_status)", failed)
    attrs = {"shot_speed": float(shots["speed"]), "time_step": time_step(law, opts),
             "bed_variant": the_bed.variant, "bed_period": the_bed.period,
             "incoming_spin": spin, "intercept_level": intercept_level(the_bed, opts.clearance),
             "aiming": "uniform incoming flux"}
    io.write_netcdf(io.shots_dataset(sets, section, attrs), output, kind="impact_shots")


def rebound_law(section: dict, shots_path, output) -> None:
    """Per-angle restitution and the constrained fit (law.nc): section = {"rebound"}."""
    from ..dem.shots import fit_law

    reb = section["rebound"]
    shots = io.read_pipeline_file(shots_path, "impact_shots")
    sets = io.shot_sets_from_dataset(shots)
    result = fit_law(sets, int(reb["bootstrap"]), int(reb["bootstrap_seed"]))
    contacts = [float(np.mean(s.contacts[s.status == 0])) if np.any(s.status == 0) else np.nan
                for s in sets]
    chosen = result[reb["fit_to"]]
    log.info("rebound law fitted to %s: a = %.4f, b = %.4f, a_y = %.4f, b_y = %.4f, "
             "chi2/dof = %.3g", reb["fit_to"], chosen["a"], chosen["b"], chosen["a_y"],
             chosen["b_y"], chosen["chi2_per_dof"])
    paper = paper_rebound_law(section)
    ds = io.law_dataset(result, reb["fit_to"], paper, [s.angle for s in sets], contacts, section,
                        {"shot_speed": shots.attrs["shot_speed"], "shots_config": shots.attrs["config"]},
                        _law_curves(chosen, paper))
    io.write_netcdf(ds, output, kind="rebound_law")


def shot_sensitivity(section: dict, output) -> None:
    """How e, e_vec and e_y depend on the shot speed, the bed variant and the reading of
    gamma_n, and how normal impacts split over impact positions: section = {"contact",
    "bed", "impact_shots", "impact_shots_sensitivity", "rebound"}."""
    from ..dem.contact import normal_restitution
    from ..dem.shots import (campaign, fit_law, head_on_restitution, normal_impact_split,
                             per_angle_statistics, speed_sweep)

    sens, shots = section["impact_shots_sensitivity"], section["impact_shots"]
    law, opts, regular = contact_law(section), shot_options(section), bed(section)
    angles, count, seed = sens["angles"], int(sens["shots_per_angle"]), int(shots["seed"])
    fit_to, speed = section["rebound"]["fit_to"], float(shots["speed"])
    start = time.perf_counter()
    by_speed = speed_sweep(regular, law, opts, sens["speeds"], angles, count, seed, fit_to)
    log.info("shot sensitivity: speed sweep done (%.1f s)", time.perf_counter() - start)
    scenarios = {
        f"{regular.variant} bed, gamma_n = {law.gamma_n:g}": (regular, law),
        f"{'random' if regular.variant == 'regular' else 'regular'} bed, gamma_n = {law.gamma_n:g}":
            (bed(section, variant="random" if regular.variant == "regular" else "regular"), law),
        f"{regular.variant} bed, gamma_n = {float(sens['alternative_gamma_n']):g}":
            (regular, contact_law(section, gamma_n=float(sens["alternative_gamma_n"]))),
    }
    by_scenario, fits, normal = [], [], None
    for name, (the_bed, the_law) in scenarios.items():
        sets = campaign(the_bed, the_law, opts, speed, angles, count, seed)
        by_scenario.append(per_angle_statistics(sets))
        fits.append(fit_law(sets, 20, seed)[fit_to])
        if normal is None and 90.0 in [float(a) for a in angles]:
            normal = normal_impact_split(sets[[float(a) for a in angles].index(90.0)])
        log.info("shot sensitivity: %s done", name)
    head_on = {"head_on_restitution": head_on_restitution(regular, law, opts, speed),
               "immobile_normal_restitution": normal_restitution(law.k_n, law.gamma_n, 1.0),
               "binary_normal_restitution": normal_restitution(law.k_n, law.gamma_n, 0.5)}
    log.info("shot sensitivity: head-on e_n = %.5f (closed form %.5f)",
             head_on["head_on_restitution"], head_on["immobile_normal_restitution"])
    ds = io.sensitivity_dataset(by_speed, by_scenario, fits, list(scenarios), sens["speeds"],
                                angles, section, normal, head_on)
    io.write_netcdf(ds, output, kind="shot_sensitivity")


def spin_shots(section: dict, dc_run_path, output) -> None:
    """Impact shots that arrive with the spin of the DC particles (results/rebound/
    spin_shots.nc): the median omega r / xi_x of the bed impacts below
    spin_shots.arrival_angle_max in the DC run at dc_run_path, then a campaign at that
    spin and the fitted law. section = {"contact", "bed", "impact_shots", "spin_shots",
    "rebound"}."""
    from ..dc.run import arrival_spin_ratio
    from ..dem.shots import (binned_restitution, campaign, fit_law, fit_per_angle,
                             per_angle_statistics)

    spin_cfg, shots = section["spin_shots"], section["impact_shots"]
    run = io.read_pipeline_file(dc_run_path, "dc_run")
    ratio, impacts = arrival_spin_ratio(
        run["per_bounce_impact_vx"].values, run["per_bounce_impact_vy"].values,
        run["per_bounce_impact_spin"].values, run["per_bounce_diameter"].values,
        float(spin_cfg["arrival_angle_max"]))
    if impacts == 0:
        raise ValueError(f"spin_shots: the DC run {dc_run_path} has no bed impact below "
                         f"{spin_cfg['arrival_angle_max']} deg to take the spin from")
    log.info("spin shots: median omega r / xi_x = %.4f over %d DC impacts below %g deg",
             ratio, impacts, spin_cfg["arrival_angle_max"])
    law, opts, the_bed = contact_law(section), shot_options(section), bed(section)
    reb = section["rebound"]
    # the same shots with and without the spin: the law's change is the spin's alone
    sets, no_spin = (campaign(the_bed, law, opts, float(shots["speed"]), spin_cfg["angles"],
                              int(spin_cfg["shots_per_angle"]), int(shots["seed"]),
                              incoming_spin=w) for w in (ratio, 0.0))
    result = fit_law(sets, int(reb["bootstrap"]), int(reb["bootstrap_seed"]))
    baseline = {"angles": per_angle_statistics(no_spin)}
    baseline[reb["fit_to"]] = fit_per_angle(baseline["angles"], reb["fit_to"])
    contacts = [float(np.mean(s.contacts[s.status == 0])) if np.any(s.status == 0) else np.nan
                for s in sets]
    chosen = result[reb["fit_to"]]
    log.info("spin shots: a = %.4f, b = %.4f, a_y = %.4f, b_y = %.4f", chosen["a"], chosen["b"],
             chosen["a_y"], chosen["b_y"])
    paper = paper_rebound_law(section)
    ds = io.law_dataset(result, reb["fit_to"], paper, [s.angle for s in sets],
                        contacts, section, {"shot_speed": float(shots["speed"]),
                                            "incoming_spin": ratio, "arrival_impacts": impacts,
                                            "arrival_angle_max": float(spin_cfg["arrival_angle_max"]),
                                            "dc_hold_up": float(run["hold_up"])},
                        _law_curves(chosen, paper))
    ds.attrs["title"] = "Impact shots arriving with the DC particles' spin, and the fitted law"
    for k in ("e", "e_vec", "e_y"):
        ds["no_spin_" + k] = ("impact_angle", baseline["angles"][k])
    for c in ("a", "b", "a_y", "b_y"):
        ds["no_spin_" + c] = ((), baseline[reb["fit_to"]][c])
    # the DC run's own bed impacts, binned by impact angle (figure 2 draws them beside)
    get = lambda k: run[f"per_bounce_{k}"].values  # noqa: E731
    dc = binned_restitution(np.stack([get("impact_vx"), get("impact_vy")], -1),
                            np.stack([get("rebound_vx"), get("rebound_vy")], -1))
    ds = ds.assign_coords(dc_angle_bin=np.arange(dc["count"].size))
    for k, name in (("impact_angle", "dc_impact_angle"), ("e_vec", "dc_e_vec"),
                    ("e_vec_err", "dc_e_vec_err"), ("e_y", "dc_e_y"), ("e_y_err", "dc_e_y_err"),
                    ("count", "dc_bounces")):
        ds[name] = ("dc_angle_bin", dc[k])
    io.annotate(ds)
    io.write_netcdf(ds, output, kind="spin_shots")


def shot_robustness(section: dict, output) -> None:
    """Stiff and extreme impact shots, each converged or with a clear outcome:
    section = {"contact", "bed", "impact_shots", "impact_shots_robustness"}."""
    from ..dem.shots import robustness_case, stiffness_scaled

    rob, shots = section["impact_shots_robustness"], section["impact_shots"]
    law, opts, the_bed = contact_law(section), shot_options(section), bed(section)
    speed, count, seed = float(shots["speed"]), int(rob["shots"]), int(shots["seed"])
    cases = [(f"k_n = {k:g}", stiffness_scaled(law, float(k)), speed, 30.0)
             for k in rob["stiffness"]]
    cases += [(f"impact angle {a:g} deg", law, speed, float(a)) for a in rob["angles"]]
    cases += [(f"shot speed {v:g}, angle {a:g} deg", law, float(v), float(a))
              for v in rob["speeds"] for a in rob["speed_angles"]]
    rows = []
    for label, case_law, v, angle in cases:
        row = robustness_case(the_bed, case_law, opts, v, angle, count, seed)
        row.update(case_label=label, k_n=case_law.k_n, gamma_n=case_law.gamma_n,
                   shot_speed=v, nominal_angle=angle)
        log.info("robustness: %s: %s (e_vec %.4f, dt error %.1e)", label, row["outcome"],
                 row["e_vec"], row["e_vec_dt_error"])
        rows.append(row)
    io.write_netcdf(io.robustness_dataset(rows, opts.steps_per_contact, count, section), output,
                    kind="shot_robustness")


def shot_convergence(section: dict, output) -> None:
    """Work-precision study of the impact shots: the discretisation error against n_c and
    the statistical error against shots per angle, each with its wall time. section =
    {"contact", "bed", "impact_shots", "shot_convergence", "rebound": {"fit_to"}}."""
    from ..dem.convergence import (QUANTITIES, at_steps, discretisation_study,
                                  spread_relative_error, statistical_study)
    from ..dem.shots import time_step

    conv, shots = section["shot_convergence"], section["impact_shots"]
    law, opts, the_bed = contact_law(section), shot_options(section), bed(section)
    speed, seed, fit_to = float(shots["speed"]), int(shots["seed"]), section["rebound"]["fit_to"]
    angles, steps = [float(a) for a in conv["angles"]], [int(n) for n in conv["steps_per_contact"]]
    reference, counts = int(conv["reference_steps_per_contact"]), [int(n) for n in conv["shots_per_angle"]]

    def step_progress(done, total, n_c, row):
        log.info("shot convergence: n_c = %d done (%d/%d), %.3f s", n_c, done, total, row["wall_time"])

    def count_progress(done, total, count, rows):
        log.info("shot convergence: N = %d done (%d/%d), %.3f s per campaign", count, done, total,
                 np.mean([r["wall_time"] for r in rows]))

    disc = discretisation_study(the_bed, law, opts, speed, angles, int(conv["shots"]), seed,
                                steps, reference, fit_to, step_progress)
    stat = statistical_study(the_bed, law, opts, speed, angles, counts, int(conv["repeats"]), seed,
                             fit_to, count_progress)
    expected = {"discretisation_order": 2.0, "statistical_exponent": -0.5}
    # the order is deterministic (same shots): 25 % off is a finding; the exponent is
    # itself a statistical estimate: three of its standard errors off is a finding
    tolerance = {"discretisation_order": np.full(len(QUANTITIES), 0.5),
                 "statistical_exponent": 3 * stat["statistical_exponent_err"]}
    for name, value in expected.items():
        measured = (disc | stat)[name]
        log.info("shot convergence: %s %s (expected %g)", name,
                 ", ".join(f"{q} {v:.2f}" for q, v in zip(QUANTITIES, measured)), value)
        off = [q for q, v, tol in zip(QUANTITIES, measured, tolerance[name])
               if not abs(v - value) <= tol]
        if off:
            log.warning("shot convergence: %s of %s is more than %.2g from %g", name,
                        ", ".join(off), float(np.max(tolerance[name])), value)
    lost = int(np.sum(disc["reference_shots_ok"] - disc["discretisation_shots_ok"]))
    if np.any(disc["discretisation_shots_ok"] != disc["reference_shots_ok"]):
        log.warning("shot convergence: the successful shots differ between n_c settings "
                    "(%d fewer in all than at the reference)", lost)
    time_steps = [time_step(law, at_steps(opts, n)) for n in steps]
    attrs = {"default_steps_per_contact": opts.steps_per_contact,
             "default_shots_per_angle": int(shots["shots_per_angle"]),
             "reference_steps_per_contact": reference,
             "discretisation_shots_per_angle": int(conv["shots"]),
             "statistical_steps_per_contact": opts.steps_per_contact,
             "repeats": int(conv["repeats"]), "fit_to": fit_to, "shot_speed": speed,
             "statistical_error_relative_uncertainty": spread_relative_error(int(conv["repeats"])),
             "expected_discretisation_order": expected["discretisation_order"],
             "expected_statistical_exponent": expected["statistical_exponent"],
             "bed_variant": the_bed.variant, "bed_period": the_bed.period}
    io.write_netcdf(io.shot_convergence_dataset(disc, stat, steps, time_steps, counts, angles,
                                                section, attrs), output, kind="shot_convergence")


def lammps_verification(section: dict, output) -> bool:
    """The impact shots cross-checked by LAMMPS on the same shots (optional rule, needs
    `lmp`): section = {"contact", "bed", "impact_shots", "verification"}. Writes every
    row's verdict; returns whether all pass (a failing row is logged, not raised: the
    file is the record, the report shows it)."""
    from ..verification import lammps

    def progress(done, total, angle):
        log.info("LAMMPS cross-check: angle %g deg done (%d/%d)", angle, done, total)

    result = lammps.run_from_settings(section, progress=progress)
    for line in lammps.format_table(result).splitlines():
        log.info("%s", line)
    ok = lammps.passed(result)
    if not ok:
        log.warning("LAMMPS cross-check: some rows fail (see crosscheck_pass in %s)", output)
    io.write_netcdf(io.lammps_verification_dataset(result, section), output,
                    kind="lammps_verification")
    return ok
