"""The one table of output names: variable -> (units or scale, long_name).

Only saltpipe.io knows variable names and units. The model is dimensionless in the paper's
scaling (§2): d the particle diameter, rho_p its density, m its mass, g' the reduced
gravity; a velocity is in sqrt(g' d), a stress in rho_p g' d, a hold-up in rho_p d, a flux
in rho_p d sqrt(g' d). A name is registered with the scale it is measured in (one of SCALES)
or with a UDUNITS unit (one of UNITS: "1", seconds, degrees). In the files (annotate) a
scaled quantity is a pure number, CF `units: "1"`, with its scale in the attribute `scale`:
a string such as "d" in `units` would be read by UDUNITS as days. Every name enters the
table through :func:`register`, which refuses a second meaning and an unknown unit.
"""
from __future__ import annotations

import numpy as np
import xarray as xr

VELOCITY = "sqrt(g' d)"
LENGTH = "d"
TIME = "sqrt(d/g')"
STRESS = "rho_p g' d"
RATE = "sqrt(g'/d)"
#: the paper's scales a registered quantity can be measured in: it is stored as a pure
#: number (units "1") with the scale in its `scale` attribute
SCALES = (VELOCITY, LENGTH, TIME, STRESS, RATE, "rho_p d", "rho_p d sqrt(g' d)", "m g'/d",
          "m sqrt(g'/d)", "1/sqrt(g' d)")
#: UDUNITS units a registered quantity can carry as they are (wall times, angles)
UNITS = ("1", "s", "degree")
#: the global comment of a file whose variables carry a scale
SCALE_COMMENT = ("A variable with a scale attribute is dimensionless in the paper's scaling "
                 "(section 2): its units are \"1\" and a value v stands for v times the scale, "
                 "with d the particle diameter, rho_p its density, m its mass and g' the reduced "
                 "gravity (scale \"sqrt(g' d)\": the velocity v sqrt(g' d)).")


#: name -> (units or scale, long_name). Add freely; keep what is here stable (docs/outputs.md).
VARIABLES: dict[str, tuple[str, str]] = {}


def register(entries: dict) -> None:
    """Add names to VARIABLES, each as (units or scale, long_name). A name keeps one meaning
    across every file: registering it again with other units or another long name is an
    error at import, and so is a unit that is neither one of SCALES nor one of UNITS."""
    for name, value in entries.items():
        if name in VARIABLES and VARIABLES[name] != value:
            raise ValueError(f"saltpipe.io.VARIABLES: {name!r} registered twice, as "
                             f"{VARIABLES[name]} and as {value}")
        if value[0] not in SCALES + UNITS:
            raise ValueError(f"saltpipe.io.VARIABLES: {name!r} has units {value[0]!r}, neither a "
                             f"scale of the paper ({', '.join(SCALES)}) nor a UDUNITS unit of "
                             f"saltpipe.io.variables.UNITS ({', '.join(UNITS)})")
        VARIABLES[name] = value


register({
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
    "jacobian_step_check": ("1", "max |J - J_check| / max(max |J|, 1), J_check: central differences of re-solves for a "
                                 "collocation member's implicit J, the step doubled for a shot member's (NaN: not checked)"),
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
    "trajectory_time": (TIME, "time since take-off along the trajectory"),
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
    "extreme_case": ("1", "index of the stiff or extreme case"),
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
})


def unit_attributes(units_or_scale: str) -> dict:
    """The CF attributes of a registered unit: {"units": "1", "scale": it} for a scale of the
    paper, {"units": it} for a UDUNITS unit."""
    if units_or_scale in SCALES:
        return {"units": "1", "scale": units_or_scale}
    return {"units": units_or_scale}


def annotate(ds: xr.Dataset) -> xr.Dataset:
    """Attach units (with scale) and long_name to every variable and coordinate of ds from
    VARIABLES, and SCALE_COMMENT to its global comment if a variable has a scale; a name
    missing from the table is an error (the table is the contract)."""
    for name in list(ds.variables):
        try:
            units, long_name = VARIABLES[name]
        except KeyError:
            raise KeyError(f"variable {name!r} has no entry in saltpipe.io.VARIABLES") from None
        ds[name].attrs.update(long_name=long_name, **unit_attributes(units))
    comment = ds.attrs.get("comment", "")
    if SCALE_COMMENT not in comment and any("scale" in v.attrs for v in ds.variables.values()):
        ds.attrs["comment"] = f"{comment}\n{SCALE_COMMENT}" if comment else SCALE_COMMENT
    return ds


def set_flags(ds: xr.Dataset, name: str, flags: dict[int, str]) -> None:
    """Make ds[name] a CF flag variable: int8 values, flag_values of the same type (CF
    §3.5), flag_meanings; values that are not whole numbers (a NaN) are an error, not cast."""
    values = ds[name].values
    if values.dtype.kind not in "biu" and not np.array_equal(values, np.round(values)):
        raise ValueError(f"{name}: flag values must be whole numbers, got {values}")
    # (in place: assigning ds[name] would merge, and copy, the whole dataset)
    ds.variables[name].data = values.astype(np.int8)
    ds[name].attrs.update(flag_values=np.array(sorted(flags), dtype=np.int8),
                          flag_meanings=" ".join(flags[k] for k in sorted(flags)))


def _markdown_cell(text: str) -> str:
    return text.replace("|", "\\|").replace("<", "&lt;").replace(">", "&gt;")


def variables_markdown() -> str:
    """The text of docs/variables.md: every name of VARIABLES with its units, scale and
    long_name, in alphabetical order (docs/make_variables.py writes it; a test keeps it in
    step)."""
    lines = [
        "# Output variables",
        "",
        "Generated from `saltpipe.io.VARIABLES` by `python docs/make_variables.py`; do not edit.",
        "Every variable and coordinate of every netCDF file under `results/` is one of these",
        "names and carries the `units` and `long_name` below, and the `scale` if it has one.",
        "The model is dimensionless in the paper's scaling (§2): d the particle diameter, rho_p",
        "its density, m its mass, g' the reduced gravity. A scaled quantity is stored as a pure",
        "number, `units: \"1\"`, with its scale in the attribute `scale`: a value v of a variable",
        "of scale `sqrt(g' d)` is the velocity v sqrt(g' d). `units` without a scale is a UDUNITS",
        "unit: `1` (dimensionless), `s` (wall-clock seconds), `degree`. DC datasets give their",
        "means under the PT's names, with `_err` for the statistical error. A status variable",
        "explains its codes in `flag_values` and `flag_meanings`.",
        "",
        "| name | units | scale | meaning |",
        "| --- | --- | --- | --- |",
    ]
    for name in sorted(VARIABLES):
        registered, long_name = VARIABLES[name]
        attrs = unit_attributes(registered)
        lines.append(f"| `{name}` | {attrs['units']} | {_markdown_cell(attrs.get('scale', ''))} "
                     f"| {_markdown_cell(long_name)} |")
    return "\n".join(lines) + "\n"
