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
