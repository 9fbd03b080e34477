"""A sweep as one result (results/sweep.nc): every case of the config along `case`, with
its thresholds, its fold, the small-M laws of the PT ((C7), (C8) and the numerical PT's
limit), the DC's small-M slope and its maximum, the DC against the PT at the grid's least
M, and the validity audit summarised; open_sweep reads it back on the sweep's own axes.

Every number is read from the per-case files (pt_analytic, pt_numeric, dc) or computed by
the functions that made them (pt.analytic.small_hold_up_beta, dc.statistics.
small_hold_up_slope): no second copy of a formula.
"""
from __future__ import annotations

import numpy as np
import xarray as xr

from ..dc.status import STATUS_CLASSES, STATUS_FLAGS
from ..dc.statistics import small_hold_up_slope
from ..grids import case_name
from ..params import Flow, ReboundLaw
from ..pt.stability import dilute_end_value
from .netcdf import make_dataset, open_dataset
from .pt import in_law_range, stable_pt_value
from .variables import VARIABLES, register, set_flags

#: the quantities compared, DC against the stable PT, at the grid's least hold-up
COMPARED = ("flux", "jump_height", "jump_length")
#: a convergence-check difference departs past both this many standard errors and this
#: fraction of the grid run's value (dc_check_departures)
CHECK_DEPARTURE_SIGMAS, CHECK_DEPARTURE_FRACTION = 3.0, 0.1

register({
    "Sh_over_critical": ("1", "the Sh / Sh_c(St) of the analytical PT with the paper's law that "
                              "the sweep generated the case from (NaN: given by its Sh)"),
    "critical_shields_numeric": ("rho_p g' d", "transport threshold Sh_c of the numerical PT, "
                                               "with the rebound law used"),
    "beta_c5": ("1", "beta = C_D xi_y+(0) at M -> 0 of the high-w branch, (C5): "
                     "a_y St sqrt(Sh/18) - b_y with the rebound law used"),
    "dc_flux_per_hold_up": ("sqrt(g'/d)", "the DC's Q/M at small M: the fit Q = s M through the "
                                          "origin over its runs within a factor 10 of the "
                                          "grid's least M (weighted by their errors)"),
    "dc_flux_per_hold_up_err": ("sqrt(g'/d)", "standard error of dc_flux_per_hold_up"),
    "dc_slope_runs": ("1", "the DC runs the small-M slope is fitted to"),
    "dc_slope_largest_hold_up": ("rho_p d", "the largest hold-up of the runs the small-M slope "
                                            "is fitted to"),
    "small_hold_up": ("rho_p d", "the least simulated hold-up of the case's DC grid"),
    **{f"dc_small_{q}": (VARIABLES[q][0], f"the DC's {VARIABLES[q][1]} at small_hold_up")
       for q in COMPARED},
    **{f"dc_small_{q}_err": (VARIABLES[q][0], f"statistical error of dc_small_{q}") for q in COMPARED},
    **{f"pt_small_{q}": (VARIABLES[q][0], f"the stable numerical PT's {VARIABLES[q][1]} at "
                                          "small_hold_up (pt_small_dilute; NaN beyond its "
                                          "stable branch)")
       for q in COMPARED},
    "pt_small_dilute": ("1", "the pt_small_* values are interpolated linearly in M between the "
                             "numerical PT's M -> 0 end and its least stable member of M > 0, "
                             "small_hold_up lying between them (1), or between its stable "
                             "members in log M (0)"),
    "pt_small_impact_angle": ("degree", "impact angle of the stable numerical PT at small_hold_up"),
    "pt_small_impact_speed": ("sqrt(g' d)", "impact speed of the stable numerical PT at "
                                            "small_hold_up"),
    "pt_small_in_law_range": ("1", "the impact of the stable numerical PT at small_hold_up lies in "
                                   "the impact shots' calibrated range (1), outside it (0), or "
                                   "the PT has none there (-1)"),
    "dc_small_status": ("1", "status of the DC run at small_hold_up"),
    "dc_small_checks_failed": ("1", "checks of the DC run at small_hold_up past their failure bound"),
    "dc_max_flux": ("rho_p d sqrt(g' d)", "the largest flux Q of the case's DC runs"),
    "dc_max_flux_err": ("rho_p d sqrt(g' d)", "statistical error of dc_max_flux"),
    "dc_max_flux_hold_up": ("rho_p d", "the simulated hold-up of the run of the largest Q"),
    "dc_max_flux_hold_up_over_fold": ("1", "dc_max_flux_hold_up over the numerical PT's M_max"),
    "dc_deposition_hold_up": ("rho_p d", "the least hold-up of the case's DC runs flagged as "
                                         "deposition (NaN: none)"),
    **{f"dc_runs_{name}": ("1", f"DC runs of the case whose status is {name.replace('_', ' ')}")
       for name in STATUS_CLASSES},
    "dc_runs_saltating": ("1", "DC runs of the case with a flux and no deposition flag"),
    "dc_check_departures": ("1", "differences (variant and quantity) of the case's convergence "
                                 "check past both 3 standard errors and 10 % of the grid run's "
                                 "value"),
    "dc_worst_overlap_p99": ("1", "the largest contact_overlap_p99 of the case's DC runs"),
    "dc_worst_travel_p99": ("1", "the largest contact_travel_p99 of the case's DC runs"),
    "dc_impacts_in_law_range": ("1", "mean over the case's DC runs of impacts_in_law_range"),
    "case_index": ("1", "index of a case of the sweep (its order in the config)"),
})


def _scalar(ds, name):
    return float(ds[name]) if ds is not None and name in ds else np.nan


def _law(numeric: xr.Dataset) -> ReboundLaw | None:
    try:
        return ReboundLaw(*(float(numeric.attrs[f"rebound_{k}"]) for k in ("a", "b", "a_y", "b_y")),
                          source=str(numeric.attrs.get("rebound_source", "paper")))
    except (KeyError, ValueError):
        return None


def _stable_end_ratio(numeric: xr.Dataset) -> float:
    """Q/M = L/t_f of the numerical PT's member of largest w (the stable branch's M -> 0)."""
    if numeric.sizes.get("rebound_vy", 0) == 0:
        return np.nan
    end = int(np.argmax(numeric["rebound_vy"].values))
    return float(numeric["jump_length"].values[end] / numeric["flight_time"].values[end])


def pt_small_value(numeric: xr.Dataset, name: str, hold_up: float) -> tuple[float, int]:
    """The stable numerical PT's `name` at hold_up: between its stable members
    (stable_pt_value), else, below the least of them, from its dilute end M = 0, the
    member of largest rebound velocity (pt.stability.dilute_end_value; the flux through
    Q/M, L/t_f at the end). Returns
    (value, 1 if from the dilute end else 0)."""
    value = float(stable_pt_value(numeric, name, hold_up))
    if np.isfinite(value) or numeric is None or "stable" not in numeric:
        return value, 0
    along = np.argsort(numeric["rebound_vy"].values, kind="stable")    # the M -> 0 end last
    M = numeric["hold_up"].values[along]
    values = numeric[name].values.astype(float)[along]
    if name == "flux":
        with np.errstate(invalid="ignore", divide="ignore"):
            values = np.where(M > 0, values / M, (numeric["jump_length"].values
                                                  / numeric["flight_time"].values)[along])
    value = float(dilute_end_value(M, values, numeric["stable"].values[along] == 1, hold_up))
    if name == "flux":
        value *= hold_up
    return value, int(np.isfinite(value))


def check_departures(dc: xr.Dataset) -> int:
    """How many of a case's convergence-check differences (check_<q>_diff over variants and
    COMPARED) depart: past CHECK_DEPARTURE_SIGMAS standard errors and past
    CHECK_DEPARTURE_FRACTION of the grid run's value (0 without a check)."""
    if "check_variant" not in dc.dims:
        return 0
    count = 0
    for q in COMPARED:
        diff, err = dc[f"check_{q}_diff"].values, dc[f"check_{q}_diff_err"].values
        base = dc[f"check_{q}"].values - diff
        with np.errstate(invalid="ignore"):
            count += int(((np.abs(diff) > CHECK_DEPARTURE_SIGMAS * err)
                          & (np.abs(diff) > CHECK_DEPARTURE_FRACTION * np.abs(base))).sum())
    return count


def case_row(St: float, Sh: float, analytic: xr.Dataset, numeric: xr.Dataset,
             dc: xr.Dataset | None, law_range: dict) -> dict:
    """The sweep's variables of one case, {name: value} (checks on check_variant apart)."""
    row = {"critical_shields": _scalar(analytic, "critical_shields"),
           "critical_shields_numeric": _scalar(numeric, "critical_shields")}
    row["shields_over_critical_analytic"] = Sh / row["critical_shields"]
    row["shields_over_critical"] = Sh / row["critical_shields_numeric"]
    row["below_threshold"] = int(Sh <= row["critical_shields_numeric"])
    row["fold_hold_up"], row["fold_flux"] = _scalar(numeric, "fold_hold_up"), _scalar(numeric, "fold_flux")
    row["flux_per_hold_up_stable_end"] = _stable_end_ratio(numeric)
    row["flux_per_hold_up_c7"] = _scalar(analytic, "flux_per_hold_up_c7")
    row["flux_per_hold_up_c8"] = _scalar(analytic, "flux_per_hold_up_c8")
    from ..pt.analytic import small_hold_up_beta   # (here: scipy.optimize is slow to import)

    law = _law(numeric)
    row["beta_c5"] = small_hold_up_beta(Flow(St, Sh), law) if law is not None else np.nan
    nan_names = ("dc_flux_per_hold_up", "dc_flux_per_hold_up_err", "dc_slope_largest_hold_up",
                 "small_hold_up", "pt_small_impact_angle", "pt_small_impact_speed", "dc_max_flux",
                 "dc_max_flux_err", "dc_max_flux_hold_up", "dc_max_flux_hold_up_over_fold",
                 "dc_deposition_hold_up", "dc_worst_overlap_p99", "dc_worst_travel_p99",
                 "dc_impacts_in_law_range",
                 *(f"{who}_small_{q}" for who in ("dc", "pt") for q in COMPARED),
                 *(f"dc_small_{q}_err" for q in COMPARED))
    row.update(dict.fromkeys(nan_names, np.nan))
    row.update(dc_slope_runs=0, dc_small_status=-1, dc_small_checks_failed=0,
               pt_small_in_law_range=-1, pt_small_dilute=0, dc_runs_saltating=0, dc_check_departures=0, **{f"dc_runs_{k}": 0 for k in STATUS_CLASSES})
    if dc is None or dc.sizes.get("hold_up_target", 0) == 0:
        return row
    M, Q = dc["hold_up"].values, dc["flux"].values
    fit = small_hold_up_slope(M, Q, dc["flux_err"].values)
    row.update(dc_flux_per_hold_up=fit["slope"], dc_flux_per_hold_up_err=fit["slope_err"],
               dc_slope_runs=fit["runs"], dc_slope_largest_hold_up=fit["largest"])
    k = int(np.argmin(M))
    row["small_hold_up"] = float(M[k])
    for q in COMPARED:
        row[f"dc_small_{q}"] = float(dc[q].values[k])
        row[f"dc_small_{q}_err"] = float(dc[f"{q}_err"].values[k])
        row[f"pt_small_{q}"], dilute = pt_small_value(numeric, q, float(M[k]))
        row["pt_small_dilute"] = max(row["pt_small_dilute"], dilute)
    if "impact_angle" in numeric and "impact_speed" in numeric:
        row["pt_small_impact_angle"] = pt_small_value(numeric, "impact_angle", float(M[k]))[0]
        row["pt_small_impact_speed"] = pt_small_value(numeric, "impact_speed", float(M[k]))[0]
        if np.isfinite(row["pt_small_impact_angle"]) and np.isfinite(row["pt_small_impact_speed"]):
            row["pt_small_in_law_range"] = int(in_law_range(row["pt_small_impact_angle"],
                                                            row["pt_small_impact_speed"], law_range))
    status = dc["status"].values.astype(int)
    row["dc_small_status"] = int(status[k])
    row["dc_small_checks_failed"] = int(sum(int(dc[v].values[k]) == 2 for v in dc.data_vars
                                            if v.startswith("check_") and dc[v].dims == ("hold_up_target",)))
    finite = np.isfinite(Q)
    if finite.any():
        top = int(np.nanargmax(Q))
        row.update(dc_max_flux=float(Q[top]), dc_max_flux_err=float(dc["flux_err"].values[top]),
                   dc_max_flux_hold_up=float(M[top]),
                   dc_max_flux_hold_up_over_fold=float(M[top]) / row["fold_hold_up"])
    deposit = dc["deposition"].values == 1
    if deposit.any():
        row["dc_deposition_hold_up"] = float(M[deposit].min())
    row["dc_runs_saltating"] = int((finite & (np.nan_to_num(Q) > 0) & ~deposit).sum())
    row["dc_check_departures"] = check_departures(dc)
    for name, codes in STATUS_CLASSES.items():
        row[f"dc_runs_{name}"] = int(np.isin(status, codes).sum())
    for src, dst, reduce in (("contact_overlap_p99", "dc_worst_overlap_p99", np.nanmax),
                             ("contact_travel_p99", "dc_worst_travel_p99", np.nanmax),
                             ("impacts_in_law_range", "dc_impacts_in_law_range", np.nanmean)):
        if src in dc and np.isfinite(dc[src].values).any():
            row[dst] = float(reduce(dc[src].values))
    return row


def sweep_dataset(cases: list[dict], law_range: dict, config_section) -> xr.Dataset:
    """results/sweep.nc: cases = [{"St", "Sh", "Sh_over_critical" (None: given by Sh),
    "analytic", "numeric", "dc" (Datasets; dc None without a grid)}] in the config's order;
    law_range: the impact shots' calibrated range (stages.law_range)."""
    rows = [case_row(float(c["St"]), float(c["Sh"]), c["analytic"], c["numeric"], c.get("dc"),
                     law_range) for c in cases]
    names = list(rows[0]) if rows else []
    data = {name: ("case", np.array([r[name] for r in rows])) for name in names}
    variants = next((list(c["dc"]["check_variant"].values) for c in cases
                     if c.get("dc") is not None and "check_variant" in c["dc"].dims), [])
    if variants:
        for q in COMPARED:
            for suffix in ("_diff", "_diff_err"):
                table = np.full((len(cases), len(variants)), np.nan)
                for i, c in enumerate(cases):
                    dc = c.get("dc")
                    if dc is not None and "check_variant" in dc.dims:
                        table[i] = dc[f"check_{q}{suffix}"].values
                data[f"check_{q}{suffix}"] = (("case", "check_variant"), table)
        data["check_hold_up"] = ("case", np.array([_scalar(c.get("dc"), "check_hold_up")
                                                   for c in cases]))
    coords = {"case": np.array([case_name(c["St"], c["Sh"]) for c in cases], dtype=object),
              "St": ("case", np.array([float(c["St"]) for c in cases])),
              "Sh": ("case", np.array([float(c["Sh"]) for c in cases])),
              "Sh_over_critical": ("case", np.array([np.nan if c.get("Sh_over_critical") is None
                                                     else float(c["Sh_over_critical"])
                                                     for c in cases]))}
    if variants:
        coords["check_variant"] = np.array(variants, dtype=object)
    ds = make_dataset(data, coords, "A sweep: every case's thresholds, fold, small-M laws, DC "
                      "against PT and validity audit", config_section,
                      {"law_range_angles": [float(a) for a in law_range["angles"]],
                       "law_range_speeds": [float(v) for v in law_range["speeds"]]})
    set_flags(ds, "below_threshold", {0: "above", 1: "below"})
    set_flags(ds, "pt_small_in_law_range", {-1: "no_member", 0: "outside", 1: "inside"})
    set_flags(ds, "dc_small_status", {-1: "no_dc_run", **STATUS_FLAGS})
    return ds


def open_sweep(path="results/sweep.nc") -> xr.Dataset:
    """results/sweep.nc on the sweep's own axes: (St, Sh_over_critical) when every case was
    given by Sh_over_critical, else (St, Sh); a case off the grid (an explicit one) leaves
    NaN where the grid has no case."""
    ds = open_dataset(path)
    key = ("Sh_over_critical" if np.isfinite(ds["Sh_over_critical"].values).all() else "Sh")
    names = ds["case"].values
    out = ds.drop_vars("case").assign_coords(case_index=("case", np.arange(len(names))))
    out = out.set_index(case=["St", key]).unstack("case")
    out["case_name"] = xr.DataArray(np.full(out["case_index"].shape, "", dtype=object),
                                    dims=out["case_index"].dims, coords=out["case_index"].coords)
    for i, name in enumerate(names):
        at = np.argwhere(out["case_index"].values == i)
        if at.size:
            out["case_name"].values[tuple(at[0])] = name
    return out


__all__ = ["sweep_dataset", "open_sweep", "case_row", "check_departures", "COMPARED",
           "STATUS_CLASSES"]
