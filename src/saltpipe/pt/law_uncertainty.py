"""The rebound law's statistical uncertainty carried through the PT models.

The fitted law (a, b, a_y, b_y; eqs 2.10-2.11) comes with bootstrap samples of its fit
(law.nc rebound_law_samples). For one law, :func:`law_solution` keeps what the study
compares: the numerical PT family of one case (§2.1; collocation, exact angle) solved
through its fold, M_max = max over w of M(w) and Q there, Q of the branch above the fold
(the stable one, w > w_fold) at given hold-ups (and, :func:`branch_flux`, on a grid of M
between its members), and the analytical Sh_c(St) = min over w of S(0) (Appendix A) at
given St. Solving it for every sample gives the spread of each quantity (:func:`spread`)
that the law's statistical error makes.
"""
from __future__ import annotations

import time
import warnings

import numpy as np

from ..params import Flow, NumericOptions, ReboundLaw
from .analytic import critical_shields
from .numeric import (STATUS_CONVERGED, family_quantities, member_at_hold_up, member_quantities,
                      numeric_family)
from .stability import stable_branch_value

#: the quantiles of a spread (a central 95 % band)
SPREAD_QUANTILES = (0.025, 0.975)


def law_solution(flow: Flow, law: ReboundLaw, options: NumericOptions, hold_ups,
                 St_values) -> dict:
    """What the study keeps of the PT with one rebound law.

    hold_ups (h,): M at which Q of the branch above the fold is solved for (Brent's method
    on M(w), as for the profiles); St_values (s,): St of the analytical Sh_c. Returns
    status (the family's), fold_hold_up, fold_flux, fold_rebound_vy, flux_at_hold_up (h,),
    critical_shields (s,) and case_critical_shields (the analytical Sh_c at the case's St;
    NaN where not found), the converged members above the fold (branch_member_hold_up,
    branch_member_flux: for :func:`branch_flux`) and wall_time (s). Where the family has
    no fold (below the threshold, a failure) its quantities are NaN.
    """
    start = time.perf_counter()
    hold_ups = np.asarray(hold_ups, float)
    family = numeric_family(flow, law, options)
    out = {"status": family.status, "fold_hold_up": np.nan, "fold_flux": np.nan,
           "fold_rebound_vy": np.nan, "flux_at_hold_up": np.full(hold_ups.size, np.nan),
           "branch_member_hold_up": np.empty(0), "branch_member_flux": np.empty(0)}
    if family.status == STATUS_CONVERGED:
        s = family.scalars
        out.update(fold_hold_up=s["fold_hold_up"], fold_flux=s["fold_flux"],
                   fold_rebound_vy=s["fold_rebound_vy"])
        for k, target in enumerate(hold_ups):
            member = member_at_hold_up(family, float(target), options)
            if member is not None and member.converged:
                out["flux_at_hold_up"][k] = member_quantities(member, flow)["flux"]
        upper = [q for q, m in zip(family_quantities(family), family.members)
                 if q and m.converged and m.w >= s["fold_rebound_vy"]]
        out["branch_member_hold_up"] = np.array([q["hold_up"] for q in upper])
        out["branch_member_flux"] = np.array([q["flux"] for q in upper])
    out["critical_shields"] = _critical_shields(St_values, law)
    out["case_critical_shields"] = float(_critical_shields([flow.St], law)[0])
    out["wall_time"] = time.perf_counter() - start
    return out


def branch_flux(solution: dict, hold_ups) -> np.ndarray:
    """Q of a law_solution's branch above the fold at hold_ups, linear in log M between its
    members (pt.stability.stable_branch_value); NaN outside their range and above M_max."""
    m = solution["branch_member_hold_up"]
    return np.asarray(stable_branch_value(m, solution["branch_member_flux"], np.ones(m.size, bool),
                                          np.asarray(hold_ups, float),
                                          fold_hold_up=solution["fold_hold_up"]), float)


def _critical_shields(St_values, law: ReboundLaw) -> np.ndarray:
    found = [critical_shields(float(St), law) for St in St_values]
    return np.array([f.critical_shields if f.status == 0 else np.nan for f in found])


def spread(values, axis: int = 0) -> dict:
    """The spread over the samples (axis) of values: the standard deviation (ddof = 1),
    std, and the SPREAD_QUANTILES, q025 and q975, over the finite samples; NaN where fewer
    than two are."""
    values = np.asarray(values, float)
    enough = np.count_nonzero(np.isfinite(values), axis=axis) >= 2
    with warnings.catch_warnings():   # (all-NaN slices: masked below)
        warnings.simplefilter("ignore", RuntimeWarning)
        std = np.nanstd(values, axis=axis, ddof=1)
        low, high = np.nanquantile(values, SPREAD_QUANTILES, axis=axis)
    return {"std": np.where(enough, std, np.nan), "q025": np.where(enough, low, np.nan),
            "q975": np.where(enough, high, np.nan)}
