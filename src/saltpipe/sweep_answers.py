"""The four answers of a sweep (the report's section "Sweep"), computed from results/sweep.nc
(io.sweep_dataset) alone:

1. agreement: over which St, Sh/Sh_c and beta the DC's Q/M at small M agrees with (C7)
   within AGREEMENT, and with the numerical PT's M -> 0 limit;
2. departures: each case that departs, put in one class: "DC numerics" (its least-M run
   failed a check of the validity audit, or did not converge, or its convergence check
   departs: io.sweep.check_departures), "PT law extrapolated" (the stable PT member at that
   M impacts outside the impact shots' calibrated range, so the PT applies the rebound law
   beyond the data it was fitted to), "both", or "neither" (the model's physics, as far as
   the checks can tell);
3. the largest beta: Q_DC/Q_PT and H_DC/H_PT at the least hold-up, H against the paper's
   "roughly half" (paper.yaml: its value within its tolerance);
4. below the threshold: whether the DC carries a flux where the PT has no trajectory, at
   which Sh/Sh_c and with what Q/M.

Cases below the PT's threshold (below_threshold = 1) have no PT to compare with: they are
left out of 1-3 and make up 4. Each answer is a dict of numbers; the report words them.
"""
from __future__ import annotations

import numpy as np
import xarray as xr

from .dc.status import STATUS_CLASSES

#: "agrees within 20 %": |Q/M of the DC over the reference - 1| at most this
AGREEMENT = 0.2
#: the classes of a departing case
DEPARTURE_CLASSES = ("DC numerics", "PT law extrapolated", "both", "neither")


def _values(ds: xr.Dataset, name: str) -> np.ndarray:
    return np.asarray(ds[name].values, float) if name in ds else np.full(ds.sizes["case"], np.nan)


def _ratio(a, b) -> np.ndarray:
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(np.isfinite(a) & np.isfinite(b) & (b > 0), a / b, np.nan)


def _status_names(ds: xr.Dataset) -> list[str]:
    var = ds["dc_small_status"]
    names = dict(zip((int(v) for v in np.atleast_1d(var.attrs.get("flag_values", []))),
                     str(var.attrs.get("flag_meanings", "")).split()))
    return [names.get(int(c), f"status {int(c)}") for c in var.values]


def _span(values: np.ndarray, mask: np.ndarray) -> tuple[float, float]:
    picked = values[mask & np.isfinite(values)]
    return (float(picked.min()), float(picked.max())) if picked.size else (np.nan, np.nan)


def comparable(ds: xr.Dataset) -> np.ndarray:
    """The cases with a PT to compare with and a DC slope: above the threshold, with DC runs."""
    return ((ds["below_threshold"].values == 0) & (ds["dc_slope_runs"].values > 0)
            & np.isfinite(_values(ds, "dc_flux_per_hold_up")))


def agreement(ds: xr.Dataset, tolerance: float = AGREEMENT) -> dict:
    """Answer 1. For each reference ("c7": (C7); "pt": the numerical PT's stable limit):
    the ratio DC/reference per case, which cases agree within tolerance (a difference
    within two standard errors of the DC's slope counts as agreeing too), and the spans
    of St, Sh/Sh_c and beta over the agreeing cases, with the least beta of a departing
    case ("first_departure_beta")."""
    dc, err = _values(ds, "dc_flux_per_hold_up"), _values(ds, "dc_flux_per_hold_up_err")
    usable = comparable(ds)
    beta, St, over = _values(ds, "beta_c5"), _values(ds, "St"), _values(ds, "shields_over_critical")
    out = {"tolerance": tolerance, "cases": usable}
    for key, ref_name in (("c7", "flux_per_hold_up_c7"), ("pt", "flux_per_hold_up_stable_end")):
        ref = _values(ds, ref_name)
        ratio = _ratio(dc, ref)
        ratio_err = _ratio(np.nan_to_num(err), ref)
        known = usable & np.isfinite(ratio)
        agrees = known & ((np.abs(ratio - 1.0) <= tolerance)
                          | (np.abs(ratio - 1.0) <= 2.0 * ratio_err))
        departs = known & ~agrees
        out[key] = {"ratio": ratio, "ratio_err": ratio_err, "agrees": agrees, "departs": departs,
                    "St": _span(St, agrees), "Sh_over_critical": _span(over, agrees),
                    "beta": _span(beta, agrees),
                    "first_departure_beta": _span(beta, departs)[0]}
    return out


def departure_class(ds: xr.Dataset) -> list[str]:
    """Answer 2's class of every case (DEPARTURE_CLASSES; "" for a case that is not
    comparable), whether or not it departs: the checks say the same of an agreeing case."""
    numerics = ((ds["dc_small_checks_failed"].values > 0)
                | np.isin(ds["dc_small_status"].values, STATUS_CLASSES["not_converged"])
                | (ds["dc_check_departures"].values > 0))
    extrapolated = ds["pt_small_in_law_range"].values == 0
    usable = comparable(ds)
    out = []
    for k in range(ds.sizes["case"]):
        if not usable[k]:
            out.append("")
        elif numerics[k] and extrapolated[k]:
            out.append("both")
        else:
            out.append("DC numerics" if numerics[k] else
                       "PT law extrapolated" if extrapolated[k] else "neither")
    return out


def departures(ds: xr.Dataset, agreed: dict | None = None) -> dict:
    """Answer 2: {case name: (class, ratio to (C7), ratio to the PT, every DC run flagged
    deposition)} for every case departing from (C7) or from the numerical PT, and the count
    of each class."""
    agreed = agreed or agreement(ds)
    classes = departure_class(ds)
    departing = agreed["c7"]["departs"] | agreed["pt"]["departs"]
    deposited = ds["dc_runs_saltating"].values == 0
    cases = {str(ds["case"].values[k]): (classes[k], float(agreed["c7"]["ratio"][k]),
                                         float(agreed["pt"]["ratio"][k]), bool(deposited[k]))
             for k in np.flatnonzero(departing)}
    counts = {c: sum(1 for v in cases.values() if v[0] == c) for c in DEPARTURE_CLASSES}
    return {"cases": cases, "counts": counts}


def largest_beta(ds: xr.Dataset, claim: dict) -> dict | None:
    """Answer 3 at the comparable case of largest beta, and at the largest beta among those
    whose DC the checks pass ("trusted": class "neither" or "PT law extrapolated"):
    Q_DC/Q_PT and H_DC/H_PT at the least hold-up with their errors, and whether H_DC/H_PT is
    the paper's value within its tolerance (claim: paper.yaml's
    dc_over_pt_height_small_hold_up). None without a comparable case."""
    beta = _values(ds, "beta_c5")
    usable = comparable(ds) & np.isfinite(beta)
    if not usable.any():
        return None
    classes = departure_class(ds)

    def at(k: int) -> dict:
        out = {"case": str(ds["case"].values[k]), "beta": float(beta[k]),
               "Sh_over_critical": float(ds["shields_over_critical"].values[k]),
               "hold_up": float(ds["small_hold_up"].values[k]), "class": classes[k]}
        for q, sym in (("flux", "Q"), ("jump_height", "H"), ("jump_length", "L")):
            dc, pt = float(ds[f"dc_small_{q}"].values[k]), float(ds[f"pt_small_{q}"].values[k])
            err = float(ds[f"dc_small_{q}_err"].values[k])
            out[sym] = dc / pt if pt > 0 else np.nan
            out[sym + "_err"] = err / pt if pt > 0 else np.nan
        value, tol = float(claim["value"]), float(claim["tolerance"])
        out["half"] = bool(np.isfinite(out["H"]) and abs(out["H"] - value) <= tol * value)
        return out

    top = int(np.nanargmax(np.where(usable, beta, -np.inf)))
    trusted = usable & np.isin(classes, ("neither", "PT law extrapolated"))
    result = {"largest": at(top), "trusted": None}
    if trusted.any():
        result["trusted"] = at(int(np.nanargmax(np.where(trusted, beta, -np.inf))))
    return result


def below_threshold(ds: xr.Dataset) -> list[dict]:
    """Answer 4: every case below the PT's threshold with DC runs: its Sh/Sh_c, the DC's
    Q/M slope with its error, the runs that keep a flux without deposition out of all,
    and the least-M run's status."""
    names = _status_names(ds)
    runs = sum(ds[f"dc_runs_{c}"].values for c in STATUS_CLASSES)
    out = []
    for k in np.flatnonzero((ds["below_threshold"].values == 1) & (runs > 0)):
        out.append({"case": str(ds["case"].values[k]),
                    "Sh_over_critical": float(ds["shields_over_critical"].values[k]),
                    "slope": float(ds["dc_flux_per_hold_up"].values[k]),
                    "slope_err": float(ds["dc_flux_per_hold_up_err"].values[k]),
                    "saltating": int(ds["dc_runs_saltating"].values[k]), "runs": int(runs[k]),
                    "status": names[k],
                    "transport": bool(ds["dc_runs_saltating"].values[k] > 0)})
    return out


__all__ = ["AGREEMENT", "DEPARTURE_CLASSES", "comparable", "agreement", "departure_class",
           "departures", "largest_beta", "below_threshold"]
