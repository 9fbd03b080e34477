"""Results as xarray Datasets in netCDF: the one table of names, units and long names.

Only this module knows variable names and units. Units are those of the paper's scaling
(§2): d the particle diameter, rho_p its density, g' the reduced gravity; a velocity is in
sqrt(g' d), a stress in rho_p g' d, a hold-up in rho_p d, a flux in rho_p d sqrt(g' d).
Every file carries provenance (saltpipe version, git commit, the config section that made
it and its SHA-256) and is written atomically.
"""
from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import numpy as np
import xarray as xr

from . import __version__
from .config import section_hash

VELOCITY = "sqrt(g' d)"
LENGTH = "d"
TIME = "sqrt(d/g')"
STRESS = "rho_p g' d"
RATE = "sqrt(g'/d)"

#: name -> (units, long_name). Add freely; keep what is here stable (OUTPUTS.md).
VARIABLES: dict[str, tuple[str, str]] = {
    # periodic trajectory (PT)
    "rebound_vy": (VELOCITY, "vertical rebound velocity xi_y+(0), the PT family coordinate w"),
    "rebound_vx": (VELOCITY, "horizontal rebound velocity xi_x+(0)"),
    "rebound_speed": (VELOCITY, "rebound speed |xi+(0)|"),
    "rebound_angle": ("degree", "rebound angle psi = atan(xi_y+(0)/xi_x+(0))"),
    "impact_vx": (VELOCITY, "horizontal impact velocity xi_x-(0)"),
    "impact_vy": (VELOCITY, "vertical impact velocity xi_y-(0) (negative: downwards)"),
    "impact_speed": (VELOCITY, "impact speed |xi-(0)|"),
    "impact_angle": ("degree", "impact angle theta; analytical PT: asin((a_y/(e_y+b_y))^2), eq. (A9)"),
    "e": ("1", "restitution e = |xi+(0)|/|xi-(0)| = a - b sin(theta)"),
    "e_y": ("1", "vertical restitution e_y = -xi_y+(0)/xi_y-(0)"),
    "flight_time": (TIME, "time of flight t_f of one jump"),
    "apex_time": (TIME, "time t_M at the apex of the jump"),
    "jump_height": (LENGTH, "jump height H"),
    "jump_length": (LENGTH, "jump length L"),
    "fluid_shear_rate": (RATE, "fluid shear rate of the linear profile, U(H)/H"),
    "fluid_velocity_apex": (VELOCITY, "fluid velocity U(H) at the apex height"),
    "fluid_stress_bed": (STRESS, "fluid shear stress at the bed S(0)"),
    "particle_stress_bed": (STRESS, "particle shear stress at the bed s(0) = Sh - S(0)"),
    "vertical_mass_flux": (VELOCITY, "vertical volume flux of ascending particles Phi = c+ xi_y+"),
    "concentration_bed": ("1", "particle volume concentration at the bed c(0) = c+(0) + c-(0)"),
    "concentration_bed_ascending": ("1", "concentration of ascending particles at the bed c+(0)"),
    "flux": ("rho_p d sqrt(g' d)", "horizontal particle flux per unit width Q"),
    "hold_up": ("rho_p d", "mass hold-up M, particle volume per unit bed area"),
    "jacobian": ("1", "Jacobian of the jump map at fixed M, closed form (Appendix B)"),
    "jacobian_fd_discrepancy": ("1", "max |J_closed - J_finite_difference| / max |J_closed|"),
    "eigenvalue_real": ("1", "real part of the eigenvalues of the jump-map Jacobian"),
    "eigenvalue_imag": ("1", "imaginary part of the eigenvalues of the jump-map Jacobian"),
    "max_abs_eigenvalue": ("1", "largest eigenvalue modulus of the jump-map Jacobian"),
    "stable": ("1", "linearly stable periodic trajectory (1) or not (0)"),
    "status": ("1", "solver status"),
    # numerical PT: profiles and solver diagnostics
    "height_fraction": ("1", "normalised height y/H of the profiles"),
    "profile_hold_up": ("rho_p d", "hold-up M of a stable-branch member whose profiles are given"),
    "fluid_velocity": (VELOCITY, "fluid velocity U(y)"),
    "particle_vx_ascending": (VELOCITY, "horizontal velocity of ascending particles xi_x+(y)"),
    "particle_vx_descending": (VELOCITY, "horizontal velocity of descending particles xi_x-(y)"),
    "particle_vx": (VELOCITY, "concentration-weighted mean horizontal particle velocity"),
    "concentration": ("1", "particle volume concentration c(y) = c+ + c-"),
    "particle_stress": (STRESS, "particle shear stress s(y)"),
    "fluid_stress": (STRESS, "fluid shear stress S(y) = Sh - s(y)"),
    "jacobian_step_check": ("1", "relative change of the FD Jacobian when its step is halved (NaN: not checked)"),
    "stability_status": ("1", "status of the stability computation of the member"),
    "solver_nodes": ("1", "mesh nodes (collocation) or integrator steps (shooting) of the member"),
    "solver_message": ("1", "how the member was solved, or why it failed"),
    "hold_up_cap_sensitivity": ("1", "relative change of M when the concentration cap goes to cap_alternative (NaN: not checked)"),
    "flux_cap_sensitivity": ("1", "relative change of Q when the concentration cap goes to cap_alternative (NaN: not checked)"),
    "stability_changes": ("1", "number of changes of stability along the family"),
    "low_end_hold_up": ("rho_p d", "M of the low-w end member (0 unless the continuation left that end)"),
    "high_end_hold_up": ("rho_p d", "M of the high-w end member (0 to solver accuracy)"),
    "family_wall_time": ("s", "wall time of the family solve"),
    "stability_wall_time": ("s", "wall time of the stability analysis"),
    # family-wide scalars
    "critical_shields": (STRESS, "critical Shields number Sh_c = min over w of S(0)"),
    "critical_rebound_vy": (VELOCITY, "rebound velocity w at which S(0) is smallest"),
    "rebound_vy_min": (VELOCITY, "low-w end of the family (M = 0)"),
    "rebound_vy_max": (VELOCITY, "high-w end of the family (M = 0)"),
    "fold_rebound_vy": (VELOCITY, "rebound velocity w at the fold, where M is largest"),
    "fold_hold_up": ("rho_p d", "largest hold-up of the family, M at the fold"),
    "fold_flux": ("rho_p d sqrt(g' d)", "flux Q at the fold"),
    "stability_boundary_rebound_vy": (VELOCITY, "w where the largest |eigenvalue| crosses 1"),
    "flux_per_hold_up_stable_end": (RATE, "Q/M = L/t_f at the high-w end (M -> 0)"),
    "flux_per_hold_up_c7": (RATE, "small-M law (C7) of Q/M"),
    "flux_per_hold_up_c8": (RATE, "large-beta small-M law (C8) of Q/M"),
    "a": ("1", "rebound law e = a - b sin(theta): a, fitted to the definition rebound.fit_to"),
    "b": ("1", "rebound law e = a - b sin(theta): b, fitted to the definition rebound.fit_to"),
    "a_y": ("1", "rebound law e_y = a_y/sqrt(sin(theta)) - b_y: a_y"),
    "b_y": ("1", "rebound law e_y = a_y/sqrt(sin(theta)) - b_y: b_y = a_y - a + b"),
    **{f"{c}_err": ("1", f"bootstrap standard error of {c}") for c in ("a", "b", "a_y", "b_y")},
    **{f"alt_{c}": ("1", f"{c} fitted to the other definition of e (not rebound.fit_to)")
       for c in ("a", "b", "a_y", "b_y")},
    **{f"alt_{c}_err": ("1", f"bootstrap standard error of alt_{c}") for c in ("a", "b", "a_y", "b_y")},
    **{f"paper_{c}": ("1", f"the paper's {c} (§3)") for c in ("a", "b", "a_y", "b_y")},
    # figure 12 trajectory
    "time": (TIME, "time since take-off"),
    "x": (LENGTH, "horizontal position from the take-off point"),
    "y": (LENGTH, "height above the bed"),
    # critical Shields table and figure 13 curves
    "St": ("1", "fall Stokes number St"),
    "curve_St": ("1", "fall Stokes number St of the S(0)(w) curves"),
    "curve_rebound_vy": (VELOCITY, "vertical rebound velocity w of the S(0)(w) curves"),
    "fluid_stress_bed_curve": (STRESS, "fluid shear stress at the bed S(0) against w"),
    "critical_shields_St2": (STRESS, "Sh_c St^2 (the same for every St: the family scales with C_D w)"),
    # impact shots (DEM) and the rebound law
    "nominal_angle": ("degree", "impact angle the shots were aimed at"),
    "shot": ("1", "index of the shot"),
    "target_x": (LENGTH, "abscissa of the aim point on the bed"),
    "rebound_spin": (RATE, "angular velocity after the rebound (positive counter-clockwise)"),
    "contacts": ("1", "number of bed contacts during the impact"),
    "contact_steps": ("1", "time steps spent in contact during the impact"),
    "shot_status": ("1", "status of the shot"),
    "wall_time": ("s", "wall-clock time"),
    "shot_speed": (VELOCITY, "speed of the shot"),
    "e_err": ("1", "standard error of e"),
    "e_vec": ("1", "mean-vector restitution e_vec = |<v_out>|/<|v_in|>"),
    "e_vec_err": ("1", "standard error of e_vec"),
    "e_y_err": ("1", "standard error of e_y"),
    "rebound_angle_std": ("degree", "standard deviation of the rebound angle"),
    "contacts_mean": ("1", "mean number of bed contacts per impact"),
    "shots_ok": ("1", "number of shots that ended with a rebound"),
    "shots_failed": ("1", "number of shots that ended with another status"),
    "e_fit_residual": ("1", "(e - fitted law) / standard error, for the fitted definition of e"),
    "e_y_fit_residual": ("1", "(e_y - fitted law) / standard error"),
    "fit_chi2_per_dof": ("1", "chi^2 per degree of freedom of the fit"),
    "alt_fit_chi2_per_dof": ("1", "chi^2 per degree of freedom of the fit to the other definition of e"),
    "scenario": ("1", "DEM scenario: bed variant and contact damping"),
    "case": ("1", "index of the stiff or extreme case"),
    "case_label": ("1", "what the case varies"),
    "k_n": ("m g'/d", "normal spring stiffness"),
    "gamma_n": ("m sqrt(g'/d)", "normal damping coefficient"),
    "steps_per_contact": ("1", "time steps per normal contact time, n_c"),
    "shots": ("1", "number of shots"),
    "e_vec_fine": ("1", "e_vec with twice the steps per contact"),
    "e_y_fine": ("1", "e_y with twice the steps per contact"),
    "e_vec_dt_error": ("1", "|e_vec(n_c) - e_vec(2 n_c)|: time-step error of e_vec"),
    "e_y_dt_error": ("1", "|e_y(n_c) - e_y(2 n_c)|: time-step error of e_y"),
    "outcome": ("1", "converged, or what stopped the shots"),
    "jacobian_row": ("1", "row of the Jacobian: component of the next rebound velocity"),
    "jacobian_col": ("1", "column of the Jacobian: component of the current rebound velocity"),
    "mode": ("1", "index of the eigenvalue"),
}

#: Per-member variables of an analytical PT family, in file order.
ANALYTIC_MEMBERS = (
    "rebound_vx", "rebound_speed", "rebound_angle", "impact_vx", "impact_vy", "impact_speed",
    "impact_angle", "e", "e_y", "flight_time", "apex_time", "jump_height", "jump_length",
    "fluid_shear_rate", "fluid_velocity_apex", "fluid_stress_bed", "particle_stress_bed",
    "vertical_mass_flux", "concentration_bed", "concentration_bed_ascending", "flux",
    "hold_up", "max_abs_eigenvalue", "stable", "jacobian_fd_discrepancy",
)


def git_commit() -> str:
    """The commit of the saltpipe source tree, '+dirty' if it has uncommitted changes."""
    here = Path(__file__).resolve().parent
    try:
        commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=here, capture_output=True,
                                text=True, timeout=10, check=True).stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"],
                               cwd=here, capture_output=True, text=True, timeout=10).stdout
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return commit + ("+dirty" if dirty.strip() else "")


def provenance(config_section) -> dict:
    """Global attributes that say what made a file."""
    return {
        "Conventions": "CF-1.10",
        "source": "saltpipe",
        "references": "Valance & Berzi, J. Fluid Mech. (2022), saltation over rigid bumpy beds",
        "saltpipe_version": __version__,
        "git_commit": git_commit(),
        "config": json.dumps(config_section, sort_keys=True),
        "config_sha256": section_hash(config_section),
    }


def annotate(ds: xr.Dataset) -> xr.Dataset:
    """Attach units and long_name to every variable and coordinate of ds from VARIABLES;
    a name missing from the table is an error (the table is the contract)."""
    for name in list(ds.variables):
        try:
            units, long_name = VARIABLES[name]
        except KeyError:
            raise KeyError(f"variable {name!r} has no entry in saltpipe.io.VARIABLES") from None
        ds[name].attrs.update(units=units, long_name=long_name)
    return ds


def _status_attrs(flags: dict[int, str]) -> dict:
    return {"flag_values": np.array(sorted(flags), dtype=np.int8),
            "flag_meanings": " ".join(flags[k] for k in sorted(flags))}


def analytic_family_dataset(family, config_section) -> xr.Dataset:
    """Dataset of one analytical PT family (results/pt_analytic/<case>.nc)."""
    from .pt.analytic import STATUS_FLAGS

    m = family.members
    n = len(m["rebound_vy"]) if m else 0
    empty = np.empty(0)
    data = {name: ("rebound_vy", m.get(name, empty)) for name in ANALYTIC_MEMBERS}
    data["status"] = ("rebound_vy", m.get("status", np.empty(0, dtype=np.int8)))
    eig = m.get("eigenvalues", np.empty((0, 2), dtype=complex))
    data["eigenvalue_real"] = (("rebound_vy", "mode"), eig.real)
    data["eigenvalue_imag"] = (("rebound_vy", "mode"), eig.imag)
    data["jacobian"] = (("rebound_vy", "jacobian_row", "jacobian_col"),
                        m.get("jacobian", np.empty((0, 2, 2))))
    for name, value in family.scalars.items():
        data[name] = ((), value)
    ds = xr.Dataset(
        data,
        coords={"rebound_vy": m.get("rebound_vy", empty), "mode": [0, 1],
                "jacobian_row": ["rebound_vx", "rebound_vy"],
                "jacobian_col": ["rebound_vx", "rebound_vy"]},
    )
    annotate(ds)
    ds["status"].attrs.update(_status_attrs(STATUS_FLAGS))
    ds["stable"].attrs.update(flag_values=np.array([0, 1], dtype=np.int8),
                              flag_meanings="unstable stable")
    law = family.law
    ds.attrs.update(
        title=f"Analytical periodic-trajectory family, St = {family.flow.St:g}, Sh = {family.flow.Sh:g}",
        St=family.flow.St, Sh=family.flow.Sh, members=n,
        status=np.int8(family.status), status_message=family.message,
        rebound_source=law.source, rebound_a=law.a, rebound_b=law.b,
        rebound_a_y=law.a_y, rebound_b_y=law.b_y,
        **provenance(config_section),
    )
    return ds


def trajectory_dataset(traj: dict, St: float, config_section) -> xr.Dataset:
    """Dataset of one analytical trajectory x(t), y(t) (figure 12)."""
    scalars = ("rebound_vy", "rebound_vx", "impact_vx", "impact_vy", "flight_time",
               "apex_time", "jump_height", "jump_length", "fluid_velocity_apex", "impact_angle")
    ds = xr.Dataset({"x": ("time", traj["x"]), "y": ("time", traj["y"]),
                     **{k: ((), traj[k]) for k in scalars}},
                    coords={"time": traj["time"]})
    annotate(ds)
    ds.attrs.update(title=f"Analytical periodic trajectory, St = {St:g}, "
                          f"w = {traj['rebound_vy']:g}", St=St, **provenance(config_section))
    return ds


def critical_shields_dataset(table: dict, config_section) -> xr.Dataset:
    """Dataset of Sh_c(St) and the curves S(0)(w) (results/pt_analytic/critical_shields.nc)."""
    from .pt.analytic import STATUS_FLAGS

    ds = xr.Dataset(
        {"critical_shields": ("St", table["critical_shields"]),
         "critical_rebound_vy": ("St", table["critical_rebound_vy"]),
         "critical_shields_St2": ("St", table["critical_shields"] * table["St"] ** 2),
         "status": ("St", table["status"]),
         "fluid_stress_bed_curve": (("curve_St", "curve_rebound_vy"), table["curves"])},
        coords={"St": table["St"], "curve_St": table["curve_St"],
                "curve_rebound_vy": table["curve_rebound_vy"]},
    )
    annotate(ds)
    ds["status"].attrs.update(_status_attrs(STATUS_FLAGS))
    ds.attrs.update(title="Critical Shields number of the analytical PT model",
                    **provenance(config_section))
    return ds


def make_dataset(data: dict, coords: dict, title: str, config_section, attrs=None) -> xr.Dataset:
    """A Dataset from {name: (dims, values)} with units, long names and provenance."""
    ds = xr.Dataset(data, coords=coords)
    annotate(ds)
    ds.attrs.update(title=title, **(attrs or {}), **provenance(config_section))
    return ds


def shots_dataset(sets, config_section, attrs) -> xr.Dataset:
    """Per-shot results of an impact-shot campaign (results/rebound/shots.nc)."""
    from .dem.bounce import STATUS_FLAGS

    dims = ("nominal_angle", "shot")
    count = min(s.status.size for s in sets)
    stack = lambda f: np.array([f(s)[:count] for s in sets])  # noqa: E731
    ds = make_dataset(
        {"target_x": (dims, stack(lambda s: s.target_x)),
         "shot_status": (dims, stack(lambda s: s.status)),
         "impact_vx": (dims, stack(lambda s: s.impact[:, 0])),
         "impact_vy": (dims, stack(lambda s: s.impact[:, 1])),
         "rebound_vx": (dims, stack(lambda s: s.rebound[:, 0])),
         "rebound_vy": (dims, stack(lambda s: s.rebound[:, 1])),
         "rebound_spin": (dims, stack(lambda s: s.rebound[:, 2])),
         "contacts": (dims, stack(lambda s: s.contacts)),
         "contact_steps": (dims, stack(lambda s: s.steps)),
         "wall_time": ("nominal_angle", np.array([s.wall_time for s in sets]))},
        {"nominal_angle": [s.angle for s in sets], "shot": np.arange(count)},
        "Impact shots on the rigid bumpy bed", config_section, attrs)
    ds["shot_status"].attrs.update(_status_attrs(STATUS_FLAGS))
    return ds


def shot_sets_from_dataset(ds: xr.Dataset):
    """The ShotSets of a shots.nc dataset (inverse of shots_dataset)."""
    from .dem.shots import ShotSet

    sets = []
    for i, angle in enumerate(ds["nominal_angle"].values):
        row = ds.isel(nominal_angle=i)
        sets.append(ShotSet(
            angle=float(angle), speed=float(ds.attrs["shot_speed"]),
            target_x=row["target_x"].values, status=row["shot_status"].values,
            impact=np.stack([row["impact_vx"].values, row["impact_vy"].values], -1),
            rebound=np.stack([row["rebound_vx"].values, row["rebound_vy"].values,
                              row["rebound_spin"].values], -1),
            contacts=row["contacts"].values, steps=row["contact_steps"].values,
            wall_time=float(row["wall_time"])))
    return sets


_PER_ANGLE = ("e", "e_err", "e_vec", "e_vec_err", "e_y", "e_y_err", "impact_speed",
              "rebound_angle", "rebound_angle_std", "shots_ok", "shots_failed")


def law_dataset(result: dict, fit_to: str, paper_law, nominal_angles, contacts_mean,
                config_section, attrs=None) -> xr.Dataset:
    """Per-angle restitution, the fitted law and the paper's (results/rebound/law.nc).

    a, b, a_y, b_y fit the definition fit_to of e (e_vec or e); alt_* fit the other one.
    The *_err of the coefficients are bootstrap standard errors.
    """
    per_angle = result["angles"]
    chosen, other = result[fit_to], result["e" if fit_to == "e_vec" else "e_vec"]
    data = {k: ("impact_angle", per_angle[k]) for k in _PER_ANGLE}
    data["nominal_angle"] = ("impact_angle", np.asarray(nominal_angles, float))
    data["contacts_mean"] = ("impact_angle", np.asarray(contacts_mean, float))
    data["e_fit_residual"] = ("impact_angle", chosen["e_residual"])
    data["e_y_fit_residual"] = ("impact_angle", chosen["e_y_residual"])
    data["fit_chi2_per_dof"] = ((), chosen["chi2_per_dof"])
    data["alt_fit_chi2_per_dof"] = ((), other["chi2_per_dof"])
    for c in ("a", "b", "a_y", "b_y"):
        data[c] = ((), chosen[c])
        data[c + "_err"] = ((), chosen[c + "_bootstrap_err"])
        data["alt_" + c] = ((), other[c])
        data["alt_" + c + "_err"] = ((), other[c + "_bootstrap_err"])
        data["paper_" + c] = ((), getattr(paper_law, c))
    return make_dataset(data, {"impact_angle": per_angle["impact_angle"]},
                        "Restitution of impacts on the rigid bumpy bed and the fitted rebound law",
                        config_section, {"fit_to": fit_to, "alt_fit_to": "e" if fit_to == "e_vec" else "e_vec",
                                         **(attrs or {})})


def rebound_law_from_dataset(ds: xr.Dataset):
    """The fitted ReboundLaw stored in a law.nc dataset."""
    from .params import ReboundLaw

    a, b, a_y = (float(ds[k]) for k in ("a", "b", "a_y"))
    # b_y is stored too; recompute it so that the constraint holds to round-off
    return ReboundLaw(a=a, b=b, a_y=a_y, b_y=a_y - a + b, source="fitted")


_SENSITIVITY = ("e", "e_err", "e_vec", "e_vec_err", "e_y", "e_y_err", "impact_angle")
for _group, _dims in (("speed", "shot_speed"), ("scenario", "scenario")):
    for _name in _SENSITIVITY:
        VARIABLES[f"{_name}_by_{_group}"] = (
            VARIABLES[_name][0], f"{VARIABLES[_name][1]}, by {_dims.replace('_', ' ')} and angle")
    for _c in ("a", "b", "a_y", "b_y", "fit_chi2_per_dof"):
        VARIABLES[f"{_c}_by_scenario"] = (VARIABLES[_c][0], f"{VARIABLES[_c][1]}, by scenario")


def sensitivity_dataset(by_speed, by_scenario, fits, scenarios, speeds, angles, config_section):
    """e, e_vec, e_y against shot speed and DEM scenario (results/rebound/sensitivity.nc)."""
    data = {f"{k}_by_speed": (("shot_speed", "nominal_angle"), by_speed[k]) for k in _SENSITIVITY}
    for k in _SENSITIVITY:
        data[f"{k}_by_scenario"] = (("scenario", "nominal_angle"), np.array([r[k] for r in by_scenario]))
    for c in ("a", "b", "a_y", "b_y"):
        data[f"{c}_by_scenario"] = ("scenario", np.array([f[c] for f in fits]))
    data["fit_chi2_per_dof_by_scenario"] = ("scenario", np.array([f["chi2_per_dof"] for f in fits]))
    return make_dataset(data, {"shot_speed": np.asarray(speeds, float),
                               "nominal_angle": np.asarray(angles, float),
                               "scenario": np.array(scenarios, dtype=object)},
                        "Sensitivity of the restitution to shot speed, bed variant and damping",
                        config_section)


def robustness_dataset(rows, steps_per_contact, shots, config_section):
    """Stiff and extreme impact shots, one row per case (results/rebound/robustness.nc)."""
    keys = [k for k in rows[0] if k not in ("case_label", "outcome")]
    data = {k: ("case", np.array([r[k] for r in rows])) for k in keys}
    data["case_label"] = ("case", np.array([r["case_label"] for r in rows], dtype=object))
    data["outcome"] = ("case", np.array([r["outcome"] for r in rows], dtype=object))
    return make_dataset(data, {"case": np.arange(len(rows))},
                        "Impact shots in stiff and extreme cases", config_section,
                        {"steps_per_contact": steps_per_contact, "shots_per_case": shots})


NUMERIC_PROFILES = ("fluid_velocity", "particle_vx_ascending", "particle_vx_descending",
                    "particle_vx", "concentration", "particle_stress", "fluid_stress")
for _name in NUMERIC_PROFILES + ("jump_height", "jump_length", "flux", "rebound_vy"):
    VARIABLES["profile_" + _name] = (VARIABLES[_name][0],
                                     VARIABLES[_name][1] + ", of the member at profile_hold_up")


def numeric_family_dataset(family, stability, cap, profiles_by_member, profile_members,
                           heights, config_section) -> xr.Dataset:
    """Dataset of one numerical PT family (results/pt_numeric/<case>.nc): members along
    rebound_vy with their profiles on height_fraction, and the profiles of the stable-branch
    members at the config's hold-ups (profile_hold_up)."""
    from .pt.numeric import STATUS_FLAGS, member_quantities

    flow = family.flow
    members = family.members
    n = len(members)
    names = [k for k in ANALYTIC_MEMBERS if k not in ("max_abs_eigenvalue", "stable",
                                                      "jacobian_fd_discrepancy", "fluid_shear_rate")]
    rows = [member_quantities(m, flow) if m.geometry is not None and np.isfinite(m.vertical_flux)
            else {} for m in members]
    data = {k: ("rebound_vy", np.array([r.get(k, np.nan) for r in rows])) for k in names}
    data["status"] = ("rebound_vy", np.array([m.status for m in members], np.int8))
    data["solver_message"] = ("rebound_vy", np.array([m.message for m in members], dtype=object))
    data["solver_nodes"] = ("rebound_vy", np.array([m.nodes for m in members]))
    data["wall_time"] = ("rebound_vy", np.array([m.wall_time for m in members]))
    stab = stability or {}
    if stab:
        eig = stab["eigenvalues"]
        data.update(
            jacobian=(("rebound_vy", "jacobian_row", "jacobian_col"), stab["jacobian"]),
            eigenvalue_real=(("rebound_vy", "mode"), eig.real),
            eigenvalue_imag=(("rebound_vy", "mode"), eig.imag),
            max_abs_eigenvalue=("rebound_vy", stab["max_abs_eigenvalue"]),
            stable=("rebound_vy", stab["stable"]),
            stability_status=("rebound_vy", stab["stability_status"]),
            jacobian_step_check=("rebound_vy", stab["jacobian_step_check"]),
            stability_boundary_rebound_vy=((), stab["stability_boundary_rebound_vy"]),
            stability_changes=((), stab["stability_changes"]),
            stability_wall_time=((), stab["wall_time"]))
    if cap is not None:
        data["hold_up_cap_sensitivity"] = ("rebound_vy", cap[0])
        data["flux_cap_sensitivity"] = ("rebound_vy", cap[1])
    for name in NUMERIC_PROFILES:
        data[name] = (("rebound_vy", "height_fraction"),
                      np.array([p[name] if p else np.full(len(heights), np.nan)
                                for p in profiles_by_member]).reshape(n, len(heights)))
        data["profile_" + name] = (("profile_hold_up", "height_fraction"),
                                   np.array([p[name] for _, p in profile_members]).reshape(
                                       len(profile_members), len(heights)))
    for name in ("jump_height", "jump_length", "flux", "rebound_vy"):
        data["profile_" + name] = ("profile_hold_up", np.array([q[name] for q, _ in profile_members]))
    for name, value in family.scalars.items():
        data[name] = ((), value)
    data["family_wall_time"] = ((), family.wall_time)
    coords = {"rebound_vy": [m.w for m in members], "height_fraction": np.asarray(heights, float),
              "profile_hold_up": [q["hold_up"] for q, _ in profile_members],
              "mode": [0, 1], "jacobian_row": ["rebound_vx", "rebound_vy"],
              "jacobian_col": ["rebound_vx", "rebound_vy"]}
    ds = make_dataset(data, coords, f"Numerical periodic-trajectory family, St = {flow.St:g}, "
                      f"Sh = {flow.Sh:g}", config_section,
                      {"St": flow.St, "Sh": flow.Sh, "members": n, "status": np.int8(family.status),
                       "status_message": family.message, "rebound_source": family.law.source,
                       "rebound_a": family.law.a, "rebound_b": family.law.b,
                       "rebound_a_y": family.law.a_y, "rebound_b_y": family.law.b_y})
    for var in ("status", "stability_status"):
        if var in ds:
            ds[var].attrs.update(_status_attrs(STATUS_FLAGS))
    if "stable" in ds:
        ds["stable"].attrs.update(flag_values=np.array([0, 1], dtype=np.int8),
                                  flag_meanings="unstable stable")
    return ds


for _model in ("analytic", "numeric"):
    for _name in ("rebound_vy", "hold_up", "flux", "stable", "max_abs_eigenvalue"):
        VARIABLES[f"{_model}_{_name}"] = (VARIABLES[_name][0], f"{_model} PT: {VARIABLES[_name][1]}")
    for _name, _what in (("rebound_vy", "w"), ("hold_up", "M"), ("flux", "Q")):
        VARIABLES[f"{_model}_boundary_{_name}"] = (
            VARIABLES[_name][0], f"{_model} PT: {_what} where the stability label changes")
        VARIABLES[f"{_model}_fold_{_name}"] = (VARIABLES[_name][0], f"{_model} PT: {_what} at the fold")
VARIABLES["analytic_member"] = ("1", "index of an analytical PT family member")
VARIABLES["numeric_member"] = ("1", "index of a numerical PT family member")


def stability_dataset(analytic_ds: xr.Dataset, numeric_ds: xr.Dataset, config_section) -> xr.Dataset:
    """Both families in the (M, Q) plane with their stability labels, and where each
    model's label changes (results/stability/<case>.nc)."""
    data, coords = {}, {}
    for model, ds in (("analytic", analytic_ds), ("numeric", numeric_ds)):
        dim = f"{model}_member"
        n = ds.sizes["rebound_vy"]
        coords[dim] = np.arange(n)
        for name in ("hold_up", "flux", "stable", "max_abs_eigenvalue"):
            values = ds[name].values if name in ds else np.full(n, np.nan)
            data[f"{model}_{name}"] = (dim, values)
        data[f"{model}_rebound_vy"] = (dim, ds["rebound_vy"].values)
        w_b = float(ds["stability_boundary_rebound_vy"]) if "stability_boundary_rebound_vy" in ds else np.nan
        w = ds["rebound_vy"].values
        inside = np.isfinite(w_b) and n > 1 and w[0] <= w_b <= w[-1]
        for name in ("rebound_vy", "hold_up", "flux"):
            key = "fold_" + name if name != "rebound_vy" else "fold_rebound_vy"
            data[f"{model}_fold_{name}"] = ((), float(ds[key]) if key in ds else np.nan)
            value = w_b if name == "rebound_vy" else (
                float(np.interp(w_b, w, ds[name].values)) if inside else np.nan)
            data[f"{model}_boundary_{name}"] = ((), value)
    return make_dataset(data, coords, "Stability of the periodic trajectories: analytical and "
                        "numerical families", config_section,
                        {"St": analytic_ds.attrs.get("St"), "Sh": analytic_ds.attrs.get("Sh")})


VARIABLES.update({
    "setting": ("1", "index of a solver setting of the convergence study"),
    "member": ("1", "which member: on the stable branch or at the fold"),
    "method": ("1", "collocation (solve_bvp) or shooting (DOP853 + Newton)"),
    "tolerance": ("1", "solve_bvp tolerance or shooting rtol"),
    "initial_nodes": ("1", "initial mesh nodes (collocation)"),
    "hold_up_error": ("1", "relative error of M against the finest shooting solution"),
    "flux_error": ("1", "relative error of Q against the finest shooting solution"),
})


def convergence_dataset(study: dict, defaults: dict, config_section) -> xr.Dataset:
    """Error against cost of the numerical PT methods (results/convergence/pt_numeric.nc)."""
    data = {}
    for key, value in study.items():
        data[key] = ("setting", value.astype(object) if value.dtype.kind in "US" else value)
    data["solver_nodes"] = ("setting", study["solver_nodes"])
    return make_dataset(data, {"setting": np.arange(len(study["method"]))},
                        "Numerical PT: error of M and Q against wall time", config_section,
                        {f"default_{k}": v for k, v in defaults.items()})


VARIABLES.update({
    "shields_factor": ("1", "Sh / Sh_c(St) of the case"),
    "members_failed": ("1", "members that did not converge"),
    "low_end_jump_height": (LENGTH, "jump height H of the low-w end member"),
    "fold_max_abs_eigenvalue": ("1", "largest |eigenvalue| at the member nearest the fold"),
    "low_end_max_abs_eigenvalue": ("1", "largest |eigenvalue| at the low-w end member"),
    "Sh": (STRESS, "Shields number Sh"),
})


def extremes_dataset(rows, config_section) -> xr.Dataset:
    """Stiff and extreme cases of the numerical PT (results/convergence/pt_numeric_extremes.nc)."""
    data = {k: ("case", np.array([r[k] for r in rows], dtype=object if k == "outcome" else None))
            for k in rows[0]}
    return make_dataset(data, {"case": np.arange(len(rows))},
                        "Numerical PT in stiff and extreme cases", config_section)


def write_netcdf(ds: xr.Dataset, path) -> Path:
    """Write ds to path atomically: a temporary file in the same folder, then a rename,
    so that a failed write never leaves a half-written file behind."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    try:
        ds.to_netcdf(tmp, engine="netcdf4")
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    return path


def open_dataset(path) -> xr.Dataset:
    """Open a saltpipe netCDF file fully into memory (the file is closed on return)."""
    with xr.open_dataset(path, engine="netcdf4") as ds:
        return ds.load()
