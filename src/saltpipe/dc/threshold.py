"""The onset of deposition located by bisection in the hold-up M, and the M of the largest
flux Q by a quadratic fit (the threshold study, studies.threshold). Pure numpy: the
workflow (a Snakemake checkpoint per step) only carries the state from one step to the next.

Bisection with a noisy indicator. At a midpoint M of the bracket [M_lo, M_hi], n runs
(replicates r = 0 .. n-1, their own seeds) give frozen fractions phi_r (the time average
over the steady window of the fraction of the hold-up frozen at rest, a run's
`frozen_fraction`). With their mean phi and standard error s = std(phi_r, ddof=1)/sqrt(n),
the midpoint is

- above the onset (deposition) when phi - phi_d > 2 s,
- below it when phi_d - phi > 2 s,
- undecided otherwise: more seeds (`seeds` more, up to `max_seeds`), and at the cap the
  bisection stops, its outcome "undecided",

with phi_d = dc.deposition_fraction (the flag of one run). Above: M_hi = M; below: M_lo = M.
The bracket is converged when its relative half-width (M_hi - M_lo)/(M_hi + M_lo) is at most
`tolerance`; then M_c = (M_lo + M_hi)/2 with the error (M_hi - M_lo)/2.

The midpoints are rounded to a few significant figures (round_midpoint) before they name a
run file: the canonical spelling of a number in paths (config.number_name, format 'g', six
significant figures) then reads back as the very number simulated.

Largest flux. Q(M) has a maximum where the flux saturates; its M is a maximisation, not a
bisection: the weighted least-squares parabola Q = c0 + c1 x + c2 x^2 in x = ln M through
the points around the largest Q, with the vertex x* = -c1/(2 c2) and its error from the
coefficients' covariance (linear propagation), quadratic_maximum.
"""
from __future__ import annotations

import math

import numpy as np

#: a midpoint's decision: the codes stored in the study's file (step_decision)
DECISIONS = {"below": 0, "above": 1, "undecided": 2}
#: how the bisection ended (threshold_outcome): running while steps remain
OUTCOMES = {"running": 0, "converged": 1, "undecided": 2, "max_steps": 3,
            "below_bracket": 4, "above_bracket": 5}
#: how the quadratic fit ended (flux_fit_status)
FIT_STATUS = {"ok": 0, "too_few_points": 1, "no_maximum": 2, "outside_points": 3}
#: standard errors by which the seed mean must differ from the deposition fraction
DECISION_SIGMAS = 2.0
#: significant figures a midpoint is rounded to at most (those of config.number_name)
NAME_DIGITS = 6


def decide(frozen_fractions, deposition_fraction: float,
           sigmas: float = DECISION_SIGMAS) -> tuple[str, float, float]:
    """(decision, seed mean, its standard error) of the frozen fractions of one midpoint's
    runs (NaN ones, failed runs, left out): "above" when the mean exceeds
    deposition_fraction by more than `sigmas` standard errors, "below" when it falls short
    by more, else "undecided" (also with fewer than two runs: no error to judge by)."""
    phi = np.asarray(frozen_fractions, dtype=float)
    phi = phi[np.isfinite(phi)]
    if phi.size < 2:
        return "undecided", float(phi.mean()) if phi.size else math.nan, math.nan
    mean = float(phi.mean())
    err = float(phi.std(ddof=1) / math.sqrt(phi.size))
    if mean - deposition_fraction > sigmas * err:
        return "above", mean, err
    if deposition_fraction - mean > sigmas * err:
        return "below", mean, err
    return "undecided", mean, err


def round_significant(x: float, digits: int) -> float:
    """x rounded to `digits` significant figures (as format 'g' would print it)."""
    return float(f"{float(x):.{int(digits)}g}")


def round_midpoint(lower: float, upper: float, share: float = 0.05) -> float:
    """The midpoint of [lower, upper] rounded to the fewest significant figures (at least
    2, at most NAME_DIGITS) that keep it within `share` of the bracket's width of the exact
    midpoint, so that a bisection step still takes the bracket to at most 1/2 + share of
    its width. Its canonical name (format 'g') reads back as the same float. It can equal
    an end when the bracket is narrower than NAME_DIGITS figures resolve
    (bisection_after then stops)."""
    mid = 0.5 * (lower + upper)
    for digits in range(2, NAME_DIGITS + 1):
        rounded = round_significant(mid, digits)
        if abs(rounded - mid) <= share * (upper - lower) and lower < rounded < upper:
            return rounded
    return round_significant(mid, NAME_DIGITS)


def relative_half_width(lower: float, upper: float) -> float:
    """(upper - lower)/(upper + lower): the bracket's half-width over its midpoint."""
    return (upper - lower) / (upper + lower)


def critical_hold_up(lower: float, upper: float) -> tuple[float, float]:
    """M_c and its error from a bracket: its midpoint and half-width."""
    return 0.5 * (lower + upper), 0.5 * (upper - lower)


def initial_state(bracket, tolerance: float, seeds: int, max_seeds: int, max_steps: int,
                  deposition_fraction: float) -> dict:
    """The bisection's state before any run (step 0): the bracket, the settings, no
    history, and the first midpoint with `seeds` runs (or done at once when the bracket
    is already within the tolerance). JSON-serialisable."""
    lower, upper = float(bracket[0]), float(bracket[1])
    if not 0 < lower < upper:
        raise ValueError(f"bracket {bracket!r}: needs 0 < lower < upper")
    if not (2 <= seeds <= max_seeds and max_steps >= 1 and tolerance > 0):
        raise ValueError(f"needs 2 <= seeds ({seeds}) <= max_seeds ({max_seeds}), max_steps "
                         f"({max_steps}) >= 1 and tolerance ({tolerance}) > 0")
    state = {"step": 0, "bracket": [lower, upper], "initial_bracket": [lower, upper],
             "tolerance": float(tolerance), "seeds": int(seeds), "max_seeds": int(max_seeds),
             "max_steps": int(max_steps), "deposition_fraction": float(deposition_fraction),
             "history": [], "outcome": "running", "done": False, "next": None}
    return _plan(state)


def _plan(state: dict, seeds: int | None = None, midpoint: float | None = None) -> dict:
    """Set the state's next runs, or end it: converged (with the bracket's edge noted when
    every decision went one way: the onset may lie outside the initial bracket), or out of
    steps."""
    lower, upper = state["bracket"]
    if midpoint is None:
        midpoint = round_midpoint(lower, upper)
        converged = (relative_half_width(lower, upper) <= state["tolerance"]
                     or not lower < midpoint < upper)
        if converged:
            decided = {h["decision"] for h in state["history"]}
            outcome = "converged"
            if decided == {"above"}:
                outcome = "below_bracket"
            elif decided == {"below"}:
                outcome = "above_bracket"
            return {**state, "outcome": outcome, "done": True, "next": None}
    if state["step"] >= state["max_steps"]:
        return {**state, "outcome": "max_steps", "done": True, "next": None}
    return {**state, "next": {"midpoint": float(midpoint),
                              "seeds": int(seeds if seeds is not None else state["seeds"])}}


def bisection_after(state: dict, frozen_fractions) -> dict:
    """The state after one step: the decision at state["next"]'s midpoint from its runs'
    frozen fractions (replicates 0 .. seeds-1, in order), the bracket narrowed, and the
    next runs: the new midpoint, or the same one with more seeds when undecided (the runs
    made are kept: only the new replicates run), or done."""
    if state["done"]:
        raise ValueError("the bisection is done: no further step")
    at = state["next"]
    phi = np.asarray(frozen_fractions, dtype=float)
    if phi.size != at["seeds"]:
        raise ValueError(f"step {state['step'] + 1}: {phi.size} frozen fractions for "
                         f"{at['seeds']} runs at M = {at['midpoint']:g}")
    decision, mean, err = decide(phi, state["deposition_fraction"])
    lower, upper = state["bracket"]
    if decision == "above":
        upper = at["midpoint"]
    elif decision == "below":
        lower = at["midpoint"]
    entry = {"step": state["step"] + 1, "midpoint": at["midpoint"], "seeds": at["seeds"],
             "frozen_fraction_mean": mean, "frozen_fraction_err": err, "decision": decision,
             "bracket": [lower, upper]}
    after = {**state, "step": state["step"] + 1, "bracket": [lower, upper],
             "history": state["history"] + [entry]}
    if decision == "undecided":
        if at["seeds"] >= state["max_seeds"]:
            return {**after, "outcome": "undecided", "done": True, "next": None}
        more = min(state["max_seeds"], at["seeds"] + state["seeds"])
        return _plan(after, seeds=more, midpoint=at["midpoint"])
    return _plan(after)


def runs_of(state: dict) -> list[tuple[float, int]]:
    """The runs (M, replicate) that state["next"] asks for (none when done)."""
    at = state["next"]
    return [] if at is None else [(at["midpoint"], r) for r in range(at["seeds"])]


def quadratic_maximum(hold_up, flux, flux_err, half_window: int = 2) -> dict:
    """The M of the largest flux from the points (hold_up M_i, flux Q_i +- flux_err
    sigma_i) around the largest Q: the points k-half_window .. k+half_window of the
    largest Q_k in increasing M (clipped at the ends; at least 3 needed), fitted with
    Q = c0 + c1 x + c2 x^2, x = ln M, weights 1/sigma^2 (NaN or zero errors: the median
    of the others). The coefficients' covariance (A^T W A)^-1 is scaled by chi^2/dof when
    that exceeds 1 (scatter beyond the stated errors). Returns hold_up (exp(x*)), its error
    (exp(x*) times that of x*, propagated linearly), the flux there, the coefficients, the
    points used (a mask over the input) and the status (FIT_STATUS: a fit whose parabola
    opens upwards or has its vertex outside the points used has no maximum to give)."""
    M = np.asarray(hold_up, float)
    Q = np.asarray(flux, float)
    err = np.asarray(flux_err, float)
    used = np.zeros(M.size, bool)
    out = {"hold_up": math.nan, "hold_up_err": math.nan, "flux": math.nan,
           "coefficients": np.full(3, math.nan), "used": used, "status": "too_few_points"}
    good = np.isfinite(M) & np.isfinite(Q) & (M > 0)
    if good.sum() < 3:
        return out
    index = np.nonzero(good)[0][np.argsort(M[good])]
    k = int(np.argmax(Q[index]))
    lo, hi = max(0, k - half_window), min(index.size, k + half_window + 1)
    if hi - lo < 3:   # (at an end: take the 3 nearest points)
        lo, hi = (0, 3) if lo == 0 else (index.size - 3, index.size)
    chosen = index[lo:hi]
    used[chosen] = True
    x, y, s = np.log(M[chosen]), Q[chosen], err[chosen]
    fallback = np.median(s[np.isfinite(s) & (s > 0)]) if np.any(np.isfinite(s) & (s > 0)) else 1.0
    s = np.where(np.isfinite(s) & (s > 0), s, fallback)
    A = np.column_stack([np.ones_like(x), x, x * x])
    W = 1.0 / s**2
    normal = A.T @ (A * W[:, None])
    cov = np.linalg.inv(normal)
    c = cov @ (A.T @ (W * y))
    dof = x.size - 3
    if dof > 0:
        chi2 = float(np.sum(W * (y - A @ c) ** 2))
        cov = cov * max(1.0, chi2 / dof)
    out["coefficients"] = c
    if not c[2] < 0:
        out["status"] = "no_maximum"
        return out
    x_star = -c[1] / (2.0 * c[2])
    grad = np.array([0.0, -1.0 / (2.0 * c[2]), c[1] / (2.0 * c[2] ** 2)])
    x_err = math.sqrt(max(float(grad @ cov @ grad), 0.0))
    out.update(hold_up=math.exp(x_star), hold_up_err=math.exp(x_star) * x_err,
               flux=float(c[0] + c[1] * x_star + c[2] * x_star**2),
               status="ok" if x.min() <= x_star <= x.max() else "outside_points")
    return out


def seed_means(hold_up, values, errors) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Per distinct M of runs (hold_up, values +- errors, one entry per run): (M, mean over
    its runs, its error, number of runs). The error is the larger of the seed spread's
    standard error (two runs or more) and the runs' own errors combined (sqrt(sum e^2)/n)."""
    M = np.asarray(hold_up, float)
    v = np.asarray(values, float)
    e = np.asarray(errors, float)
    distinct = np.unique(M[np.isfinite(M)])
    means, errs, counts = [], [], []
    for m in distinct:
        rows = (M == m) & np.isfinite(v)
        n = int(rows.sum())
        counts.append(n)
        if n == 0:
            means.append(math.nan)
            errs.append(math.nan)
            continue
        means.append(float(v[rows].mean()))
        own = float(np.sqrt(np.nansum(e[rows] ** 2)) / n)
        spread = float(v[rows].std(ddof=1) / math.sqrt(n)) if n > 1 else 0.0
        errs.append(max(own, spread))
    return distinct, np.array(means), np.array(errs), np.array(counts, dtype=int)
