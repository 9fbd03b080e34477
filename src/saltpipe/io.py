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

#: name -> (units, long_name). Add freely; keep what is here stable (docs/outputs.md).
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
    "time": (TIME, "time: since take-off (a trajectory), or simulated time (a DC run)"),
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
    "intercept_x": (LENGTH, "abscissa at which the incoming line crosses the intercept level "
                    "(drawn uniformly: a uniform incoming flux)"),
    "impact_x": (LENGTH, "horizontal position of the centre at the first touch (unwrapped)"),
    "impact_y": (LENGTH, "height of the centre at the first touch"),
    "rebound_spin": (RATE, "angular velocity after the rebound (positive counter-clockwise)"),
    "contacts": ("1", "number of bed contacts during the impact"),
    "contact_steps": ("1", "contact-phase time steps (of an impact shot, or of a DC run)"),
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


def _register(entries: dict) -> None:
    """Add names to VARIABLES. A name keeps one meaning across every file: registering it
    again with other units or another long name is an error at import."""
    for name, value in entries.items():
        if name in VARIABLES and VARIABLES[name] != value:
            raise ValueError(f"saltpipe.io.VARIABLES: {name!r} registered twice, as "
                             f"{VARIABLES[name]} and as {value}")
        VARIABLES[name] = value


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
        {"intercept_x": (dims, stack(lambda s: s.intercept_x)),
         "impact_x": (dims, stack(lambda s: s.impact_position[:, 0])),
         "impact_y": (dims, stack(lambda s: s.impact_position[:, 1])),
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
            intercept_x=row["intercept_x"].values, status=row["shot_status"].values,
            impact=np.stack([row["impact_vx"].values, row["impact_vy"].values], -1),
            rebound=np.stack([row["rebound_vx"].values, row["rebound_vy"].values,
                              row["rebound_spin"].values], -1),
            contacts=row["contacts"].values, steps=row["contact_steps"].values,
            wall_time=float(row["wall_time"]),
            impact_position=np.stack([row["impact_x"].values, row["impact_y"].values], -1),
            incoming_spin=float(ds.attrs.get("incoming_spin", 0.0))))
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


_register({
    **{f"{c}_by_speed": (VARIABLES[c][0], f"{VARIABLES[c][1]}, fitted at each shot speed")
       for c in ("a", "b", "a_y", "b_y")},
    "fit_chi2_per_dof_by_speed": ("1", "chi^2 per degree of freedom of the fit at each shot speed"),
    "normal_class": ("1", "class of normal (90 deg) impacts: the bed spheres touched"),
    "normal_fraction": ("1", "fraction of the normal shots in the class"),
    "normal_e": ("1", "per-shot mean restitution e of the normal shots in the class"),
    "normal_e_err": ("1", "standard error of normal_e"),
    "normal_e_vec": ("1", "mean-vector restitution e_vec of the normal shots in the class"),
    "normal_e_vec_err": ("1", "standard error of normal_e_vec"),
    **{f"no_spin_{k}": ("1", f"{k} of the same shots without incoming spin")
       for k in ("e", "e_vec", "e_y", "a", "b", "a_y", "b_y")},
    "head_on_restitution": ("1", "-v_y,out/v_y,in of a vertical shot on top of one bed sphere"),
    "immobile_normal_restitution": ("1", "closed-form normal restitution of the contact law "
                                         "against an immobile sphere (effective mass m)"),
    "binary_normal_restitution": ("1", "closed-form normal restitution of the contact law for "
                                       "two equal free spheres (effective mass m/2)"),
})


def sensitivity_dataset(by_speed, by_scenario, fits, scenarios, speeds, angles, config_section,
                        normal=None, head_on=None):
    """e, e_vec, e_y against shot speed and DEM scenario, the law fitted at each, and the
    split of normal impacts (results/rebound/sensitivity.nc)."""
    from .dem.shots import NORMAL_CLASSES

    data = {f"{k}_by_speed": (("shot_speed", "nominal_angle"), by_speed[k]) for k in _SENSITIVITY}
    for c in ("a", "b", "a_y", "b_y", "chi2_per_dof"):
        name = f"{c}_by_speed" if c != "chi2_per_dof" else "fit_chi2_per_dof_by_speed"
        if "fit_" + c in by_speed:
            data[name] = ("shot_speed", by_speed["fit_" + c])
    coords_extra = {}
    if normal is not None:
        for k in ("fraction", "e", "e_err", "e_vec", "e_vec_err"):
            data["normal_" + k] = ("normal_class", normal[k])
        coords_extra["normal_class"] = np.array(NORMAL_CLASSES, dtype=object)
    for k, v in (head_on or {}).items():
        data[k] = ((), v)
    for k in _SENSITIVITY:
        data[f"{k}_by_scenario"] = (("scenario", "nominal_angle"), np.array([r[k] for r in by_scenario]))
    for c in ("a", "b", "a_y", "b_y"):
        data[f"{c}_by_scenario"] = ("scenario", np.array([f[c] for f in fits]))
    data["fit_chi2_per_dof_by_scenario"] = ("scenario", np.array([f["chi2_per_dof"] for f in fits]))
    return make_dataset(data, {"shot_speed": np.asarray(speeds, float),
                               "nominal_angle": np.asarray(angles, float),
                               "scenario": np.array(scenarios, dtype=object), **coords_extra},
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


_register({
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


_SHOT_CONVERGENCE = ("e", "e_vec", "e_y", "a", "b", "a_y", "b_y")
_register({
    "shots_per_angle": ("1", "shots per angle N of a campaign of the statistical study"),
    "repeat": ("1", "index of an independent campaign (seed) of the statistical study"),
    "quantity": ("1", "which statistic: per-angle e, e_vec, e_y or fitted coefficient a, b, a_y, b_y"),
    "time_step": (TIME, "contact time step dt = t_c / n_c"),
    "discretisation_error": ("1", "|X(n_c) - X(reference n_c)| over the same shots; for e, e_vec, "
                             "e_y the largest over the angles"),
    "discretisation_order": ("1", "measured order p of the discretisation error ~ n_c^-p "
                             "(least squares in log-log over the finer half of n_c; 2 expected)"),
    "discretisation_wall_time": ("s", "solver wall time of the discretisation study's shots at n_c"),
    "discretisation_shots_ok": ("1", "shots of the discretisation study that ended with a rebound, at n_c"),
    "reference_wall_time": ("s", "solver wall time of the discretisation study's shots at the reference n_c"),
    "reference_shots_ok": ("1", "shots at the reference n_c that ended with a rebound"),
    "statistical_error": ("1", "standard deviation of X over independent campaigns of N shots per "
                          "angle; for e, e_vec, e_y the largest over the angles"),
    "statistical_exponent": ("1", "measured exponent q of the statistical error ~ N^q "
                             "(least squares in log-log; -1/2 expected)"),
    "statistical_exponent_err": ("1", "standard error of statistical_exponent, from the relative "
                                 "uncertainty 1/sqrt(2 (repeats - 1)) of each spread"),
    "statistical_wall_time": ("s", "mean solver wall time of one campaign of N shots per angle"),
})
for _name in _SHOT_CONVERGENCE:
    _units, _meaning = VARIABLES[_name]
    VARIABLES[f"{_name}_by_steps"] = (_units, f"{_meaning}, at each n_c (discretisation study)")
    VARIABLES[f"{_name}_reference"] = (_units, f"{_meaning}, at the reference n_c (discretisation study)")
    VARIABLES[f"{_name}_by_shots"] = (_units, f"{_meaning}, at each N and repeat (statistical study)")


def shot_convergence_dataset(discretisation: dict, statistics: dict, steps, time_steps,
                             shots_per_angle, angles, config_section, attrs) -> xr.Dataset:
    """Work-precision study of the impact shots (results/convergence/impact_shots.nc):
    the dicts of saltpipe.dem.convergence's discretisation_study and statistical_study."""
    from .dem.convergence import PER_ANGLE, QUANTITIES

    data = {}
    for q in QUANTITIES:
        per_angle = q in PER_ANGLE
        data[f"{q}_by_steps"] = (("steps_per_contact", "nominal_angle") if per_angle
                                 else "steps_per_contact", discretisation[f"{q}_by_steps"])
        data[f"{q}_reference"] = ("nominal_angle" if per_angle else (), discretisation[f"{q}_reference"])
        data[f"{q}_by_shots"] = (("shots_per_angle", "repeat", "nominal_angle") if per_angle
                                 else ("shots_per_angle", "repeat"), statistics[f"{q}_by_shots"])
    data["discretisation_error"] = (("quantity", "steps_per_contact"),
                                    discretisation["discretisation_error"])
    data["statistical_error"] = (("quantity", "shots_per_angle"), statistics["statistical_error"])
    data["discretisation_order"] = ("quantity", discretisation["discretisation_order"])
    for name in ("statistical_exponent", "statistical_exponent_err"):
        data[name] = ("quantity", statistics[name])
    for name in ("discretisation_wall_time", "discretisation_shots_ok"):
        data[name] = ("steps_per_contact", discretisation[name])
    for name in ("reference_wall_time", "reference_shots_ok"):
        data[name] = ((), discretisation[name])
    data["statistical_wall_time"] = ("shots_per_angle", statistics["statistical_wall_time"])
    data["time_step"] = ("steps_per_contact", np.asarray(time_steps, float))
    repeats = statistics["a_by_shots"].shape[1]
    coords = {"steps_per_contact": np.asarray(steps, int), "nominal_angle": np.asarray(angles, float),
              "shots_per_angle": np.asarray(shots_per_angle, int), "repeat": np.arange(repeats),
              "quantity": np.array(QUANTITIES, dtype=object)}
    return make_dataset(data, coords, "Impact shots: discretisation and statistical error against "
                        "wall time", config_section, attrs)


# --- the LAMMPS cross-check of the impact shots (saltpipe.verification.lammps) ---------------
_register({
    "lammps_steps_per_contact": ("1", "LAMMPS time steps per normal contact time, t_c / dt"),
    "lammps_time_step": (TIME, "LAMMPS time step dt = t_c / lammps_steps_per_contact"),
    "crosscheck_saltpipe": ("1", "saltpipe's e, e_vec or e_y at verification.saltpipe_steps_per_contact, "
                            "friction bound mu |f_n| as LAMMPS, paired shots"),
    "crosscheck_lammps": ("1", "LAMMPS's e, e_vec or e_y, paired shots"),
    "crosscheck_difference": ("1", "paired difference saltpipe - LAMMPS at its finest time step"),
    "crosscheck_difference_err": ("1", "standard error of crosscheck_difference (per-shot differences; "
                                  "delta method for e_vec and e_y)"),
    "crosscheck_lammps_dt_error": ("1", "|LAMMPS(coarse dt) - LAMMPS(fine dt)|: LAMMPS's time-step error "
                                   "at its finest step (first order)"),
    "crosscheck_allowed": ("1", "allowed |difference|: 3 crosscheck_difference_err + crosscheck_lammps_dt_error"),
    "crosscheck_pass": ("1", "1 if |crosscheck_difference| <= crosscheck_allowed, else 0"),
    "crosscheck_saltpipe_configured": ("1", "saltpipe's e, e_vec or e_y at impact_shots.steps_per_contact "
                                       "(friction bound mu |f_n|)"),
    "crosscheck_configured_difference": ("1", "paired difference saltpipe at impact_shots.steps_per_contact "
                                         "- LAMMPS at its finest time step"),
    "crosscheck_configured_difference_err": ("1", "standard error of crosscheck_configured_difference"),
    "crosscheck_configured_allowed": ("1", "3 crosscheck_configured_difference_err + crosscheck_lammps_dt_error"),
    "crosscheck_configured_pass": ("1", "1 if |crosscheck_configured_difference| <= "
                                   "crosscheck_configured_allowed, else 0 (for information)"),
    "crosscheck_saltpipe_positive_bound": ("1", "saltpipe's e, e_vec or e_y with its default friction "
                                           "bound mu max(f_n, 0)"),
    "friction_bound_effect": ("1", "saltpipe with mu max(f_n, 0) - saltpipe with mu |f_n|, paired shots"),
    "friction_bound_effect_err": ("1", "standard error of friction_bound_effect"),
    "shots_paired": ("1", "shots that rise through the measurement level in every run compared"),
    "shots_uncrossed_saltpipe": ("1", "shots whose rebound in saltpipe does not rise through the level"),
    "shots_uncrossed_lammps": ("1", "shots that had not risen through the level when LAMMPS stopped"),
    "saltpipe_wall_time": ("s", "wall time of saltpipe's shots at impact_shots.steps_per_contact"),
    "saltpipe_check_wall_time": ("s", "wall time of saltpipe's shots at verification.saltpipe_steps_per_contact"),
    "lammps_wall_time": ("s", "wall time of the LAMMPS process running the same shots (start-up included)"),
    "lammps_steps": ("1", "time steps of the LAMMPS run"),
    "head_on_e_n_closed_form": ("1", "normal restitution of the linear spring-dashpot against an immobile "
                                "sphere (effective mass m), closed form"),
    "head_on_e_n_free_pair": ("1", "normal restitution with a free pair's effective mass m/2 (the other "
                              "mapping of LAMMPS's damping)"),
    "head_on_e_n_saltpipe": ("1", "normal restitution of saltpipe's vertical shot on top of a bed sphere"),
    "head_on_e_n_lammps": ("1", "normal restitution of LAMMPS's vertical shot on top of a bed sphere"),
    "head_on_allowed": ("1", "allowed |LAMMPS - closed form| of the head-on shot: 2 |LAMMPS(coarse) - "
                        "LAMMPS(fine)|"),
    "head_on_pass": ("1", "1 if the head-on shot's LAMMPS e_n is within head_on_allowed of the closed form"),
})

_CROSSCHECK = {"saltpipe": "crosscheck_saltpipe", "difference": "crosscheck_difference",
               "difference_err": "crosscheck_difference_err",
               "lammps_dt_error": "crosscheck_lammps_dt_error", "allowed": "crosscheck_allowed",
               "passed": "crosscheck_pass", "saltpipe_configured": "crosscheck_saltpipe_configured",
               "configured_difference": "crosscheck_configured_difference",
               "configured_difference_err": "crosscheck_configured_difference_err",
               "configured_allowed": "crosscheck_configured_allowed",
               "configured_passed": "crosscheck_configured_pass",
               "saltpipe_positive_bound": "crosscheck_saltpipe_positive_bound",
               "friction_bound_effect": "friction_bound_effect",
               "friction_bound_effect_err": "friction_bound_effect_err"}


def lammps_verification_dataset(result: dict, config_section) -> xr.Dataset:
    """The LAMMPS cross-check of the impact shots (results/verification/lammps.nc), from
    the dict of saltpipe.verification.lammps.cross_check."""
    angle, quantity, steps = "nominal_angle", "quantity", "lammps_steps_per_contact"
    data = {name: ((angle, quantity), np.asarray(result[key]))
            for key, name in _CROSSCHECK.items()}
    data["crosscheck_lammps"] = ((angle, quantity, steps), np.asarray(result["lammps"]))
    for name in ("shots_paired", "shots_uncrossed_saltpipe", "saltpipe_wall_time",
                 "saltpipe_check_wall_time"):
        data[name] = (angle, np.asarray(result[name]))
    for name in ("shots_uncrossed_lammps", "lammps_wall_time", "lammps_steps"):
        data[name] = ((angle, steps), np.asarray(result[name]))
    data["lammps_time_step"] = (steps, np.asarray(result["time_steps"], float))
    h = result["head_on"]
    data["head_on_e_n_closed_form"] = ((), float(h["closed_form"]))
    data["head_on_e_n_free_pair"] = ((), float(h["free_pair"]))
    data["head_on_e_n_saltpipe"] = ((), float(h["saltpipe"]))
    data["head_on_e_n_lammps"] = (steps, np.array([h["lammps"][int(n)]
                                                   for n in result["steps_per_contact"]]))
    data["head_on_allowed"] = ((), float(h["allowed"]))
    data["head_on_pass"] = ((), np.int8(h["passed"]))
    coords = {angle: np.asarray(result["angles"], float),
              quantity: np.array(result["quantities"], dtype=object),
              steps: np.asarray(result["steps_per_contact"], int)}
    all_pass = bool(np.all(np.asarray(result["passed"]) == 1) and h["passed"])
    attrs = {"lammps_version": result["lammps_version"], "measurement_level": result["level"],
             "shot_speed": result["speed"], "shots_per_angle": result["shots_per_angle"],
             "seed": result["seed"], "max_time": result["max_time"],
             "saltpipe_steps_per_contact": result["saltpipe_steps_per_contact"],
             "configured_steps_per_contact": result["configured_steps_per_contact"],
             "all_pass": int(all_pass)}
    return make_dataset(data, coords, "Impact shots: saltpipe against LAMMPS on the same shots",
                        config_section, attrs)


_register({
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


def _markdown_cell(text: str) -> str:
    return text.replace("|", "\\|").replace("<", "&lt;").replace(">", "&gt;")


def variables_markdown() -> str:
    """The text of docs/variables.md: every name of VARIABLES with its units and long_name,
    in alphabetical order (docs/make_variables.py writes it; a test keeps it in step)."""
    lines = [
        "# Output variables",
        "",
        "Generated from `saltpipe.io.VARIABLES` by `python docs/make_variables.py`; do not edit.",
        "Every variable and coordinate of every netCDF file under `results/` is one of these",
        "names and carries the `units` and `long_name` below. Units follow the paper's scaling",
        "(§2): d the particle diameter, rho_p its density, g' the reduced gravity; `1` means",
        "dimensionless. DC datasets give their means under the PT's names, with `_err` for the",
        "statistical error. A status variable explains its codes in `flag_values` and",
        "`flag_meanings`.",
        "",
        "| name | units | meaning |",
        "| --- | --- | --- |",
    ]
    for name in sorted(VARIABLES):
        units, long_name = VARIABLES[name]
        lines.append(f"| `{name}` | {_markdown_cell(units)} | {_markdown_cell(long_name)} |")
    return "\n".join(lines) + "\n"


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


# --- DC simulations -------------------------------------------------------------------
_PER = {  # per-jump / per-bounce records: name -> (units, meaning)
    "impact_vx": (VELOCITY, "horizontal impact velocity xi_x-(0) at the first touch"),
    "impact_vy": (VELOCITY, "vertical impact velocity xi_y-(0) at the first touch (negative)"),
    "impact_spin": (RATE, "angular velocity at the first touch (counter-clockwise positive)"),
    "rebound_vx": (VELOCITY, "horizontal rebound velocity xi_x+(0) at the last separation"),
    "rebound_vy": (VELOCITY, "vertical rebound velocity xi_y+(0) at the last separation"),
    "rebound_spin": (RATE, "angular velocity at the last separation"),
}
_register({
    "hold_up_target": ("rho_p d", "hold-up M asked for in the config (hold_up: the one simulated)"),
    "n_particles": ("1", "number of particles of the run"),
    "moving_hold_up": ("rho_p d", "time-averaged hold-up of the particles not frozen at rest"),
    "frozen_fraction": ("1", "time-averaged fraction of the hold-up frozen at rest on the bed"),
    "deposition": ("1", "deposition regime: particles at rest on the bed (1) or not (0)"),
    "drag_rate": (STRESS, "drag the fluid gives the particles per unit bed area (particle side)"),
    "bed_momentum_rate": (STRESS, "horizontal momentum the particles give the bed in contacts "
                                  "per unit bed area and time"),
    "momentum_balance_residual": (STRESS, "s(0) from the fluid solve minus bed_momentum_rate"),
    "jump_count": ("1", "number of jumps completed in the averaging window"),
    "high_family_fraction": ("1", "fraction of the jumps higher than family_split_height"),
    "seed": ("1", "seed of the particle diameters"),
    "flight_steps": ("1", "closed-form flight steps (multirate mode)"),
    "fine_steps": ("1", "fine steps of the uniform mode"),
    "touches": ("1", "first touches of bed spheres"),
    "fluid_updates": ("1", "fluid solves (one per fluid interval)"),
    "dropped_records": ("1", "jump or bounce records lost to a full buffer (should be 0)"),
    "freezes": ("1", "times a particle was frozen at rest"),
    "releases": ("1", "times a frozen particle was released by the flow"),
    "above_grid_samples": ("1", "particle samples above the fluid grid (should be 0)"),
    "stalls": ("1", "particle-intervals taken out of the run by its guards (non-finite or runaway "
               "state, work budget exceeded); should be 0"),
    "steady_time": (TIME, "time at which the flux was found stationary (averaging starts)"),
    "end_time": (TIME, "simulated time at the end of the run"),
    "averaging_time": (TIME, "length of the averaging window"),
    "contact_time_step": (TIME, "contact time step t_c / n_c"),
    "flux_series": ("rho_p d sqrt(g' d)", "instantaneous flux Q(t) at each fluid update"),
    "moving_hold_up_series": ("rho_p d", "hold-up of the particles not frozen, at each fluid update"),
    "particle_stress_bed_series": (STRESS, "s(0)(t) from the fluid solve at each fluid update"),
    "concentration_bed_series": ("1", "c(0)(t) at each fluid update"),
    "height": (LENGTH, "height y above the fluid origin (bin centres)"),
    "dc_profile_fluid_velocity": (VELOCITY, "fluid velocity U(y), time average"),
    "dc_profile_particle_vx": (VELOCITY, "mean horizontal particle velocity xi_x(y) (volume weighted)"),
    "dc_profile_concentration": ("1", "particle volume concentration c(y)"),
    "dc_profile_particle_stress": (STRESS, "particle shear stress s(y) = Sh - S(y)"),
    "dc_profile_fluid_stress": (STRESS, "fluid shear stress S(y)"),
    "jump": ("1", "index of a jump (completed in the averaging window)"),
    "bounce": ("1", "index of a bounce (completed in the averaging window)"),
    "per_jump_end_time": (TIME, "time of the impact that ends the jump"),
    "per_jump_particle": ("1", "index of the particle"),
    "per_jump_diameter": (LENGTH, "diameter of the particle"),
    "per_jump_height": (LENGTH, "jump height H: highest centre position minus take-off height"),
    "per_jump_length": (LENGTH, "jump length L: landing x minus take-off x"),
    "per_jump_flight_time": (TIME, "duration of the jump"),
    "per_jump_impact_speed": (VELOCITY, "impact speed |xi-(0)| at the end of the jump"),
    "per_jump_rebound_speed": (VELOCITY, "rebound speed |xi+(0)| that starts the jump"),
    "per_jump_impact_angle": ("degree", "impact angle theta = atan(-xi_y-(0)/xi_x-(0))"),
    "per_jump_rebound_angle": ("degree", "rebound angle psi = atan(xi_y+(0)/xi_x+(0))"),
    "per_jump_family": ("1", "1: high family (H >= family_split_height), 0: low family"),
    "per_bounce_time": (TIME, "time of the last separation of the bounce"),
    "per_bounce_particle": ("1", "index of the particle"),
    "per_bounce_diameter": (LENGTH, "diameter of the particle"),
    **{f"per_jump_{k}": (u, m + " (of the jump's rebound and impact)") for k, (u, m) in _PER.items()},
    **{f"per_bounce_{k}": v for k, v in _PER.items()},
})
for _name in ("flux", "impact_angle", "impact_speed", "impact_vx", "impact_vy", "rebound_angle",
              "rebound_speed", "rebound_vx", "rebound_vy", "jump_height", "jump_length",
              "flight_time", "concentration_bed", "particle_stress_bed", "fluid_stress_bed",
              "drag_rate", "bed_momentum_rate", "momentum_balance_residual"):
    VARIABLES[_name + "_err"] = (VARIABLES[_name][0], "statistical error (block averages) of " + _name)
_DC_SCALARS = ("hold_up", "hold_up_target", "n_particles", "flux", "flux_err", "particle_stress_bed",
               "particle_stress_bed_err", "fluid_stress_bed", "fluid_stress_bed_err",
               "concentration_bed", "concentration_bed_err", "moving_hold_up", "frozen_fraction",
               "deposition", "drag_rate", "drag_rate_err", "bed_momentum_rate",
               "bed_momentum_rate_err", "momentum_balance_residual",
               "momentum_balance_residual_err", "jump_count", "high_family_fraction",
               *[n + s for n in ("impact_angle", "impact_speed", "impact_vx", "impact_vy",
                                 "rebound_angle", "rebound_speed", "rebound_vx", "rebound_vy",
                                 "jump_height", "jump_length", "flight_time") for s in ("", "_err")])
_DC_META = ("wall_time", "seed", "status", "contact_steps", "flight_steps", "fine_steps", "touches",
            "fluid_updates", "dropped_records", "freezes", "releases", "above_grid_samples", "stalls",
            "steady_time", "end_time", "averaging_time", "contact_time_step")
_DC_PROFILES = ("fluid_velocity", "particle_vx", "concentration", "particle_stress", "fluid_stress")



# --- DC work-precision study (results/convergence/dc/<knob>.nc) ---------------------------
_DC_STUDY_QUANTITIES = ("flux", "jump_height", "jump_length", "momentum_balance_residual")
_register({
    "knob_value": ("1", "value of the knob varied (units of the DC setting of that name)"),
    "n_particles_mean": ("1", "number of particles of a run"),
    "contact_steps_mean": ("1", "contact steps of a run"),
    "flight_steps_mean": ("1", "free-flight steps of a run"),
    **{f"{q}_mean": (VARIABLES[q][0], f"mean of {q} over the seeds of the setting")
       for q in _DC_STUDY_QUANTITIES},
    **{f"{q}_seed_err": (VARIABLES[q][0], f"statistical error of {q}_mean (seed spread / sqrt(seeds))")
       for q in _DC_STUDY_QUANTITIES},
    **{f"{q}_diff": (VARIABLES[q][0], f"{q}_mean minus that of the reference (last) setting: "
                     "the discretisation error, to within its _err")
       for q in _DC_STUDY_QUANTITIES},
    **{f"{q}_diff_err": (VARIABLES[q][0], f"statistical error of {q}_diff")
       for q in _DC_STUDY_QUANTITIES},
})


def dc_convergence_dataset(study: dict, knob: str, default: float, St: float, Sh: float,
                           hold_up: float, config_section) -> xr.Dataset:
    """Error against cost of one DC knob (see saltpipe.dc.convergence)."""
    rename = {"value": "knob_value", "n_particles": "n_particles_mean",
              "contact_steps": "contact_steps_mean", "flight_steps": "flight_steps_mean",
              **{f"{q}_err": f"{q}_seed_err" for q in _DC_STUDY_QUANTITIES}}
    data = {rename.get(k, k): ("setting", np.asarray(v)) for k, v in study.items()}
    data["status"] = ("setting", data["status"][1].astype(np.int8))
    ds = make_dataset(data, {"setting": np.arange(len(study["value"]))},
                      f"DC: error against wall time, knob {knob}", config_section,
                      {"knob": knob, "default_value": default, "St": St, "Sh": Sh,
                       "hold_up_target": hold_up,
                       "reference": "the last setting"})
    from .dc.run import STATUS_FLAGS

    ds["status"].attrs.update(_status_attrs(STATUS_FLAGS))
    ds["wall_time"].attrs["long_name"] = ("wall-clock time of one estimate (one run; for the "
                                          "knob seeds, all its runs)")
    return ds


_register({
    "run": ("1", "index of a run of the study"),
    "label": ("1", "what the case tests"),
})


def dc_extremes_dataset(rows, config_section) -> xr.Dataset:
    """DC runs in stiff and extreme cases (results/convergence/dc_extremes.nc); with no
    rows (dc_extremes.runs empty), a dataset with an empty run dimension."""
    if not rows:
        return make_dataset({}, {"run": np.arange(0)}, "DC runs in stiff and extreme cases (none)",
                            config_section)
    data = {k: ("run", np.array([r[k] for r in rows], dtype=object if k in ("label", "outcome")
                                 else None)) for k in rows[0]}
    ds = make_dataset(data, {"run": np.arange(len(rows))}, "DC runs in stiff and extreme cases",
                      config_section)
    from .dc.run import STATUS_FLAGS

    ds["status"].attrs.update(_status_attrs(STATUS_FLAGS))
    ds["outcome"].attrs["long_name"] = "how the run ended (the status flag)"
    return ds


def dc_run_dataset(result: dict, St: float, Sh: float, config_section) -> xr.Dataset:
    """One DC run (results/dc/<case>/M<value>.nc): steady averages with errors, run
    metadata, time series, profiles, every jump and bounce of the averaging window."""
    from .dc.run import STATUS_FLAGS

    s, m = result["scalars"], result["meta"]
    data = {name: ((), s[name]) for name in _DC_SCALARS}
    data.update({name: ((), m[name]) for name in _DC_META})
    series = result["series"]
    for k, name in enumerate(("flux_series", "moving_hold_up_series", "particle_stress_bed_series",
                              "concentration_bed_series"), start=1):
        data[name] = ("time", series[:, k])
    for name in _DC_PROFILES:
        data["dc_profile_" + name] = ("height", result["profiles"][name])
    jumps, bounces = result["jumps"], result["bounces"]
    jump_names = {"end_time": "time", "particle": "particle", "diameter": "diameter",
                  "height": "jump_height", "length": "jump_length", "flight_time": "flight_time",
                  "impact_speed": "impact_speed", "rebound_speed": "rebound_speed",
                  "impact_angle": "impact_angle", "rebound_angle": "rebound_angle",
                  "family": "family", **{k: k for k in _PER}}
    for out, key in jump_names.items():
        data["per_jump_" + out] = ("jump", jumps[key])
    bounce_names = {"time": "time", "particle": "particle", "diameter": "diameter",
                    **{k: k for k in _PER}}
    for out, key in bounce_names.items():
        data["per_bounce_" + out] = ("bounce", bounces[key])
    coords = {"time": series[:, 0], "height": result["height"],
              "jump": np.arange(jumps["time"].size), "bounce": np.arange(bounces["time"].size)}
    opts = result["options"]
    ds = make_dataset(data, coords, "DC simulation: one run", config_section,
                      {"St": St, "Sh": Sh, "family_split_height": opts["family_split_height"],
                       "mode": opts["mode"], "coupling": opts["coupling"],
                       "fluid_origin": opts["fluid_origin"],
                       "fluid_torque": opts.get("fluid_torque", "none")})
    ds["status"].attrs.update(_status_attrs(STATUS_FLAGS))
    return ds


def dc_case_dataset(runs: list[xr.Dataset], config_section) -> xr.Dataset:
    """One case's DC runs collected over the M grid (results/dc/<case>.nc): the scalars of
    every run on hold_up_target, and their profiles on (hold_up_target, height)."""
    runs = sorted(runs, key=lambda r: float(r["hold_up_target"]))
    targets = np.array([float(r["hold_up_target"]) for r in runs])
    names = [n for n in _DC_SCALARS if n != "hold_up_target"] + list(_DC_META)
    data = {name: ("hold_up_target", np.array([float(r[name]) for r in runs])) for name in names}
    n_height = max((r.sizes["height"] for r in runs), default=0)
    height = next((r["height"].values for r in runs if r.sizes["height"] == n_height), np.zeros(0))
    for name in _DC_PROFILES:
        table = np.full((len(runs), n_height), np.nan)
        for k, r in enumerate(runs):
            v = r["dc_profile_" + name].values
            table[k, :v.size] = v
        data["dc_profile_" + name] = (("hold_up_target", "height"), table)
    attrs = {key: runs[0].attrs[key] for key in ("St", "Sh", "family_split_height", "mode",
                                                 "coupling", "fluid_origin")} if runs else {}
    if runs:    # (a run file made before the switch existed had no fluid torque)
        attrs["fluid_torque"] = runs[0].attrs.get("fluid_torque", "none")
    ds = make_dataset(data, {"hold_up_target": targets, "height": height},
                      "DC simulations of one case over the hold-up grid", config_section, attrs)
    from .dc.run import STATUS_FLAGS

    ds["status"].attrs.update(_status_attrs(STATUS_FLAGS))
    return ds


def dc_stability_variables(stability: xr.Dataset, dc: xr.Dataset) -> xr.Dataset:
    """Where each DC run sits relative to the numerical PT branches: its hold-up over the
    fold's, and its flux over the stable branch's flux at that hold-up (NaN beyond the fold)."""
    M = dc["hold_up"].values
    fold = float(stability["numeric_fold_hold_up"])
    stable = stability["numeric_stable"].values.astype(bool)
    x, y = stability["numeric_hold_up"].values[stable], stability["numeric_flux"].values[stable]
    order = np.argsort(x)
    x, y = x[order], y[order]
    q_pt = np.full(M.size, np.nan)
    if x.size > 1:
        q_pt = np.where(M <= fold, np.interp(M, x, y, left=np.nan, right=np.nan), np.nan)
    with np.errstate(invalid="ignore", divide="ignore"):
        data = {"dc_hold_up": ("dc_run", M), "dc_flux": ("dc_run", dc["flux"].values),
                "dc_hold_up_over_fold": ("dc_run", M / fold if fold > 0 else np.full(M.size, np.nan)),
                "dc_flux_over_stable_pt": ("dc_run", dc["flux"].values / q_pt),
                "dc_beyond_fold": ("dc_run", (M > fold).astype(np.int8)),
                "dc_deposition": ("dc_run", dc["deposition"].values.astype(np.int8))}
    out = stability.assign(data).assign_coords(dc_run=np.arange(M.size))
    return annotate(out)


_register({
    "dc_run": ("1", "index of a DC run of the case (increasing hold-up)"),
    "dc_hold_up": ("rho_p d", "hold-up of a DC run"),
    "dc_flux": ("rho_p d sqrt(g' d)", "flux Q of a DC run"),
    "dc_hold_up_over_fold": ("1", "hold-up of a DC run over the numerical PT's fold hold-up M_max"),
    "dc_flux_over_stable_pt": ("1", "flux of a DC run over the stable numerical PT's flux at its "
                                    "hold-up (NaN beyond the fold)"),
    "dc_beyond_fold": ("1", "the DC run's hold-up exceeds the numerical PT's M_max (1) or not (0)"),
    "dc_deposition": ("1", "the DC run is in the deposition regime (1) or not (0)"),
})


# --- the stable numerical PT at a hold-up, and DC bounces at small impact angles ---------
def stable_pt_value(numeric: xr.Dataset, name: str, hold_up):
    """The numerical PT's value of name at hold_up (a number or an array), interpolated
    linearly in log M between the stable members of the family (results/pt_numeric/
    <case>.nc); NaN outside the stable members' range of M (in particular beyond the fold),
    or where there is no stable member."""
    hold_up = np.asarray(hold_up, float)
    out = np.full(hold_up.shape, np.nan)
    if numeric is None or name not in numeric or "hold_up" not in numeric:
        return out if out.ndim else float(out)
    m = numeric["hold_up"].values.astype(float)
    v = numeric[name].values.astype(float)
    stable = numeric["stable"].values == 1 if "stable" in numeric else np.ones(m.size, bool)
    keep = stable & np.isfinite(m) & np.isfinite(v) & (m > 0)
    if keep.any():
        order = np.argsort(m[keep])
        m, v = m[keep][order], v[keep][order]
        inside = np.isfinite(hold_up) & (hold_up >= m[0]) & (hold_up <= m[-1])
        out[inside] = np.interp(np.log(hold_up[inside]), np.log(m), v)
    return out if out.ndim else float(out)


#: the DC bounces compared with the impact shots' law at grazing angles: impact angle below this
SMALL_IMPACT_ANGLE = 5.0


def small_angle_bounces(run: xr.Dataset, max_angle: float = SMALL_IMPACT_ANGLE) -> dict:
    """Restitution and arrival spin of the bounces of one DC run (per_bounce_*) whose impact
    angle is in (0, max_angle) degrees: e = mean of |xi+|/|xi-| with its standard error
    (bounces taken as independent), the median of omega r / xi_x at the first touch (-1:
    rolling forward) and their count. NaN where there is no such bounce."""
    ivx, ivy = (np.asarray(run[f"per_bounce_impact_{k}"].values, float) for k in ("vx", "vy"))
    rvx, rvy = (np.asarray(run[f"per_bounce_rebound_{k}"].values, float) for k in ("vx", "vy"))
    theta = np.degrees(np.arctan2(-ivy, ivx))
    small = (theta > 0) & (theta < max_angle)
    n = int(small.sum())
    out = {"small_angle_e": np.nan, "small_angle_e_err": np.nan,
           "small_angle_impact_spin": np.nan, "small_angle_bounces": n}
    if n:
        e = np.hypot(rvx, rvy)[small] / np.hypot(ivx, ivy)[small]
        out["small_angle_e"] = float(e.mean())
        out["small_angle_e_err"] = float(e.std(ddof=1) / np.sqrt(n)) if n > 1 else np.nan
        if "per_bounce_impact_spin" in run and "per_bounce_diameter" in run:
            from .dc.run import arrival_spin_ratio

            out["small_angle_impact_spin"], _ = arrival_spin_ratio(
                ivx, ivy, run["per_bounce_impact_spin"].values,
                run["per_bounce_diameter"].values, max_angle)
    return out


# --- study: the fluid torque (results/studies/fluid_torque/<case>.nc) ---------------------
FLUID_TORQUE_ARMS = ("none", "stokes")
#: DC quantities of the study, each with its _err from the run files
_TORQUE_STUDY_DC = ("flux", "jump_height", "jump_length", "impact_angle", "impact_speed",
                    "particle_stress_bed")
#: quantities of the stable numerical PT beside them
_TORQUE_STUDY_PT = ("flux", "jump_height", "jump_length", "impact_angle", "impact_speed",
                    "particle_stress_bed", "e")
_register({
    "fluid_torque": ("1", "fluid torque on the spin of the DC particles: none (eq. 2.13, the "
                          "paper's model) or stokes (the spin relaxes towards half the fluid "
                          "vorticity)"),
    "small_angle_e": ("1", f"restitution e = mean |xi+(0)|/|xi-(0)| of the DC bounces with an "
                           f"impact angle below {SMALL_IMPACT_ANGLE:g} deg"),
    "small_angle_e_err": ("1", "standard error of small_angle_e (bounces taken as independent)"),
    "small_angle_impact_spin": ("1", f"median of omega r / xi_x-(0) at the first touch of the DC "
                                     f"bounces with an impact angle below {SMALL_IMPACT_ANGLE:g} "
                                     "deg (-1: arriving rolling forward)"),
    "small_angle_bounces": ("1", f"number of DC bounces with an impact angle below "
                                 f"{SMALL_IMPACT_ANGLE:g} deg in the averaging window"),
    **{f"pt_stable_{name}": (VARIABLES[name][0], f"stable numerical PT at the DC run's hold-up "
                             f"(NaN outside its stable branch): {VARIABLES[name][1]}")
       for name in _TORQUE_STUDY_PT},
})


def fluid_torque_study_dataset(none_runs: list[xr.Dataset], stokes_runs: list[xr.Dataset],
                               numeric: xr.Dataset | None, config_section) -> xr.Dataset:
    """The fluid-torque study of one case: its DC runs without (the case's own grid runs) and
    with the Stokes torque, on (fluid_torque, hold_up_target), and the stable numerical PT at
    the same hold-ups. Each arm's runs must say they were made with that arm's torque."""
    arms = {"none": sorted(none_runs, key=lambda r: float(r["hold_up_target"])),
            "stokes": sorted(stokes_runs, key=lambda r: float(r["hold_up_target"]))}
    targets = np.array([float(r["hold_up_target"]) for r in arms["none"]])
    for arm, runs in arms.items():
        got = np.array([float(r["hold_up_target"]) for r in runs])
        if got.shape != targets.shape or not np.array_equal(got, targets):
            raise ValueError(f"fluid-torque study: the {arm} runs have hold-ups {got.tolist()}, "
                             f"the none runs {targets.tolist()}")
        made = {r.attrs.get("fluid_torque", "none") for r in runs}
        if made - {arm}:
            raise ValueError(f"fluid-torque study: a run of the {arm} arm was made with "
                             f"fluid_torque = {', '.join(sorted(made - {arm}))}")
    dims = ("fluid_torque", "hold_up_target")

    def table(fn):
        return np.array([[fn(r) for r in arms[a]] for a in FLUID_TORQUE_ARMS], dtype=float)

    data = {}
    for name in ("hold_up", *[n + s for n in _TORQUE_STUDY_DC for s in ("", "_err")],
                 "jump_count", "status", "deposition", "frozen_fraction", "wall_time",
                 "contact_steps", "flight_steps", "seed"):
        data[name] = (dims, table(lambda r, name=name: float(r[name])))
    small = {a: [small_angle_bounces(r) for r in arms[a]] for a in FLUID_TORQUE_ARMS}
    for name in ("small_angle_e", "small_angle_e_err", "small_angle_impact_spin",
                 "small_angle_bounces"):
        data[name] = (dims, np.array([[row[name] for row in small[a]] for a in FLUID_TORQUE_ARMS],
                                     dtype=float))
    for name, kind in (("status", np.int8), ("deposition", np.int8),
                       ("small_angle_bounces", np.int64), ("jump_count", np.int64),
                       ("contact_steps", np.int64), ("flight_steps", np.int64), ("seed", np.int64)):
        data[name] = (dims, data[name][1].astype(kind))
    at = data["hold_up"][1][0]     # (the same particles in both arms: the same seeds)
    for name in _TORQUE_STUDY_PT:
        data[f"pt_stable_{name}"] = ("hold_up_target", stable_pt_value(numeric, name, at))
    from .dem.bounce import SPIN_RATE_PER_DRAG

    first = arms["none"][0].attrs if arms["none"] else {}
    St = float(first.get("St", np.nan))
    ds = make_dataset(data, {"fluid_torque": np.array(FLUID_TORQUE_ARMS, dtype=object),
                             "hold_up_target": targets},
                      "DC runs without and with the Stokes fluid torque on the spin, beside the "
                      "stable numerical PT", config_section,
                      {"St": St, "Sh": float(first.get("Sh", np.nan)),
                       "small_impact_angle": SMALL_IMPACT_ANGLE,
                       "spin_relaxation_rate": SPIN_RATE_PER_DRAG * 18.0 / St,   # C_D = 18/St
                       "pt_rebound_source": numeric.attrs.get("rebound_source", "") if numeric is not None else ""})
    from .dc.run import STATUS_FLAGS

    ds["status"].attrs.update(_status_attrs(STATUS_FLAGS))
    return ds
