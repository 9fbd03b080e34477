"""The accuracy, cost and robustness report (results/report/index.html and index.md).

Built only from the pipeline's own outputs: its netCDF files and Snakemake's benchmark
files; every number in the report is read from one of them (the paper's stated numbers
from saltpipe/data/paper.yaml and law.nc). The text around the numbers is fixed, and a
verdict ("agrees", "differs") is computed, never typed.

Sections: a summary (the verdicts counted, the main case's headline numbers, the total
cost), error against run time (one work-precision study per solver), stiff and extreme
cases (one table), the impact shots against LAMMPS (when verification.lammps ran),
fidelity to the paper (one table), cost of the reproduction (from the benchmark files), the
figures of the paper. Every figure carries its caption file's text (workflow/report/*.rst,
the captions of Snakemake's report too); index.html holds its figures (data URIs), so
that it reads alone, in Snakemake's report as anywhere.

(Over 500 lines: one function per section of one document, sharing its formatting
helpers; a split into a package of sections is planned with the report's redesign.)
"""
from __future__ import annotations

import base64
import html
import math
import os
import shutil
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import numpy as np
import xarray as xr
import yaml

from . import io, study_sizes, sweep_answers
from .dc.status import STATUS_CLASSES as DC_STATUS_CLASSES
from .dc.statistics import SMALL_HOLD_UP_SPAN, small_hold_up_slope
from .pt.numeric import STATUS_FLAGS as PT_STATUS_FLAGS
from .timing import parse_compile_time


# --- a tiny document model with two renderings ------------------------------------------
@dataclass
class Table:
    header: list[str]
    rows: list[list[str]]
    caption: str = ""


@dataclass
class Document:
    title: str
    blocks: list = field(default_factory=list)
    #: figure name (the PNG's stem) -> its caption (read_captions)
    captions: dict = field(default_factory=dict)

    def heading(self, level: int, text: str):
        self.blocks.append(("h", level, text))

    def para(self, text: str):
        self.blocks.append(("p", text))

    def table(self, header, rows, caption: str = ""):
        self.blocks.append(("table", Table(list(header), [list(r) for r in rows], caption)))

    def figure(self, path: str):
        """A figure (path relative to the report's folder) with its caption (captions)."""
        stem = Path(path).stem
        self.blocks.append(("figure", path, self.captions.get(
            stem, f"{stem} (the report was given no caption for it)")))

    def markdown(self) -> str:
        out = [f"# {self.title}", ""]
        for block in self.blocks:
            kind = block[0]
            if kind == "h":
                out += ["#" * (block[1] + 1) + " " + block[2], ""]
            elif kind == "p":
                out += [block[1], ""]
            elif kind == "table":
                t = block[1]
                if t.caption:
                    out += [f"*{t.caption}*", ""]
                out.append("| " + " | ".join(t.header) + " |")
                out.append("|" + "---|" * len(t.header))
                for r in t.rows:
                    out.append("| " + " | ".join(c.replace("|", "\\|") for c in r) + " |")
                out.append("")
            elif kind == "figure":
                out += [f"![{Path(block[1]).stem}]({block[1]})", "", f"*{block[2]}*", ""]
        return "\n".join(out)

    def html(self, folder=None) -> str:
        """The HTML page; with folder (the report's), each figure found there is held in
        the page as a data URI instead of a link."""
        e = html.escape

        def source(path):
            found = Path(folder) / path if folder is not None else None
            if found is None or not found.is_file():
                return e(path)
            return "data:image/png;base64," + base64.b64encode(found.read_bytes()).decode()

        out = ["<!DOCTYPE html>", "<html lang='en'><head><meta charset='utf-8'>",
               f"<title>{e(self.title)}</title>", "<style>",
               "body{font-family:Georgia,serif;max-width:70em;margin:2em auto;padding:0 1em;"
               "line-height:1.4;color:#222}",
               "table{border-collapse:collapse;margin:0.5em 0 1.5em;font-size:0.85em}",
               "th,td{border:1px solid #bbb;padding:0.2em 0.5em;text-align:left;"
               "vertical-align:top}", "th{background:#eee}",
               "caption{caption-side:top;text-align:left;font-style:italic;padding:0.3em 0}",
               "figure{margin:1em 0}", "img{max-width:100%}",
               "figcaption{font-style:italic;font-size:0.9em}", "</style></head><body>",
               f"<h1>{e(self.title)}</h1>"]
        for block in self.blocks:
            kind = block[0]
            if kind == "h":
                out.append(f"<h{block[1] + 1}>{e(block[2])}</h{block[1] + 1}>")
            elif kind == "p":
                out.append(f"<p>{e(block[1])}</p>")
            elif kind == "table":
                t = block[1]
                out.append("<table>")
                if t.caption:
                    out.append(f"<caption>{e(t.caption)}</caption>")
                out.append("<tr>" + "".join(f"<th>{e(h)}</th>" for h in t.header) + "</tr>")
                for r in t.rows:
                    out.append("<tr>" + "".join(f"<td>{e(c)}</td>" for c in r) + "</tr>")
                out.append("</table>")
            elif kind == "figure":
                out.append(f"<figure><img src='{source(block[1])}' "
                           f"alt='{e(Path(block[1]).stem)}'>"
                           f"<figcaption>{e(block[2])}</figcaption></figure>")
        out.append("</body></html>")
        return "\n".join(out)


# --- number formatting -------------------------------------------------------------------
def g(x, digits: int = 3) -> str:
    """x to `digits` significant figures; NaN as 'n/a'."""
    try:
        x = float(x)
    except (TypeError, ValueError):
        return str(x)
    if not math.isfinite(x):
        return "n/a"
    return f"{x:.{digits}g}"


def pm(x, err, digits: int = 3) -> str:
    return f"{g(x, digits)} ± {g(err, 2)}"


def pct(x, digits: int = 2) -> str:
    return "n/a" if not math.isfinite(float(x)) else f"{100 * float(x):+.{digits}g} %"


def status_name(variable: xr.DataArray, code, fallback: dict | None = None) -> str:
    """The name of a status code: from the variable's flag_values and flag_meanings (CF),
    else from fallback {code: name}, else the code itself."""
    code = int(code)
    values, meanings = variable.attrs.get("flag_values"), variable.attrs.get("flag_meanings")
    if values is not None and meanings is not None:
        names = dict(zip((int(v) for v in np.atleast_1d(values)), str(meanings).split()))
        if code in names:
            return names[code]
    return (fallback or {}).get(code, f"status {code}")


def read_captions(paths) -> dict[str, str]:
    """{figure name: caption} from the caption files (workflow/report/<name>.rst): one
    paragraph of plain text each (tests/test_report.py keeps them free of markup, so that
    docutils, for Snakemake's report, and this report show the same words)."""
    return {Path(p).stem: " ".join(Path(p).read_text(encoding="utf-8").split()) for p in paths}


def paper_claims() -> dict:
    with resources.files(__package__).joinpath("data/paper.yaml").open() as fh:
        return yaml.safe_load(fh)


def _open(path):
    return io.open_dataset(path) if path and Path(path).exists() else None


def _provenance_line(ds: xr.Dataset) -> str:
    return (f"saltpipe {ds.attrs.get('saltpipe_version', '?')}, git commit "
            f"{ds.attrs.get('git_commit', '?')}")


# --- error against run time --------------------------------------------------------------
def _shot_study(doc: Document, ds: xr.Dataset | None):
    doc.heading(2, "Impact-shot DEM")
    if ds is None:
        doc.para("No impact-shot convergence study in this run.")
        return
    doc.figure("figures/convergence_impact_shots.png")
    q = [str(x) for x in ds["quantity"].values]

    def error_rows(values, default, wall, error):
        return [[str(int(n)) + (" (default)" if n == default else ""), g(wall[k], 2)]
                + [g(error[i, k], 2) for i in range(len(q))] for k, n in enumerate(values)]

    n_c = ds["steps_per_contact"].values
    rows = error_rows(n_c, ds.attrs["default_steps_per_contact"],
                      ds["discretisation_wall_time"].values, ds["discretisation_error"].values)
    rows.append(["order p (expected " + g(ds.attrs["expected_discretisation_order"]) + ")", ""]
                + [g(ds["discretisation_order"].values[i], 3) for i in range(len(q))])
    doc.table(["n_c", "wall time (s)"] + q, rows,
              f"Discretisation error against n_c = {int(ds.attrs['reference_steps_per_contact'])} "
              f"({int(ds.attrs['discretisation_shots_per_angle'])} shots per angle; e, e_vec, e_y: "
              "largest over the angles)")
    N = ds["shots_per_angle"].values
    rows = error_rows(N, ds.attrs["default_shots_per_angle"], ds["statistical_wall_time"].values,
                      ds["statistical_error"].values)
    rows.append(["exponent q (expected " + g(ds.attrs["expected_statistical_exponent"]) + ")", ""]
                + [pm(ds["statistical_exponent"].values[i], ds["statistical_exponent_err"].values[i], 2)
                   for i in range(len(q))])
    doc.table(["shots per angle", "wall time (s)"] + q, rows,
              f"Statistical error: standard deviation over {int(ds.attrs['repeats'])} independent "
              "campaigns")
    d = list(n_c).index(ds.attrs["default_steps_per_contact"]) if ds.attrs[
        "default_steps_per_contact"] in n_c else None
    k = list(N).index(ds.attrs["default_shots_per_angle"]) if ds.attrs[
        "default_shots_per_angle"] in N else None
    if d is not None and k is not None:
        ratio = ds["discretisation_error"].values[:, d] / ds["statistical_error"].values[:, k]
        doc.para(f"At the defaults (n_c = {int(n_c[d])}, {int(N[k])} shots per angle) the "
                 "discretisation error is " + ", ".join(f"{g(r, 2)} ({name})" for name, r in zip(q, ratio))
                 + " times the statistical error"
                 + (": the accuracy of the law is set by the number of shots. " if np.all(ratio < 1)
                    else ". ")
                 + f"The smallest n_c studied costs {g(100 * ds['discretisation_wall_time'].values.min() / ds['discretisation_wall_time'].values[d], 2)} % "
                 "of the default's wall time.")


def _lammps_section(doc: Document, ds: xr.Dataset):
    """The impact shots against LAMMPS on the same shots (results/verification/lammps.nc)."""
    doc.heading(1, "Impact shots against an independent code (LAMMPS)")
    steps = [int(n) for n in ds["lammps_steps_per_contact"].values]
    coarse, fine = min(steps), max(steps)
    ic, jf = steps.index(coarse), steps.index(fine)
    nc, conf = ds.attrs["saltpipe_steps_per_contact"], ds.attrs["configured_steps_per_contact"]
    n_rows = ds["crosscheck_pass"].size
    n_pass = int(ds["crosscheck_pass"].values.sum())
    doc.para(f"LAMMPS {ds.attrs['lammps_version']} (pair_style gran/hooke, the bed frozen) runs "
             f"the same {int(ds.attrs['shots_per_angle'])} shots per angle as saltpipe, at speed "
             f"{g(ds.attrs['shot_speed'])}, with saltpipe's contact law and LAMMPS's friction bound "
             f"mu |f_n| in both; the rebound is measured where it rises through y = "
             f"{g(ds.attrs['measurement_level'], 4)}, above the bed's reach, exactly in both. "
             f"Difference = saltpipe (t_c/{nc}) - LAMMPS (t_c/{fine}), paired over the shots that "
             f"cross in every run; a row passes if |difference| <= 3 SE + |LAMMPS(t_c/{coarse}) - "
             f"LAMMPS(t_c/{fine})|, LAMMPS's own time-step error (its contacts start at the "
             f"overlap a step lands on: first order). {n_pass} of {n_rows} rows pass.")
    rows = []
    for i, angle in enumerate(ds["nominal_angle"].values):
        for q, name in enumerate(ds["quantity"].values):
            at = {"nominal_angle": i, "quantity": q}
            v = {k: ds[k][at].values for k in ds.data_vars if "quantity" in ds[k].dims}
            rows.append([g(angle), str(name), g(v["crosscheck_saltpipe"], 6),
                         g(v["crosscheck_lammps"][ic], 6), g(v["crosscheck_lammps"][jf], 6),
                         pm(v["crosscheck_difference"], v["crosscheck_difference_err"], 2),
                         g(v["crosscheck_allowed"], 2),
                         "pass" if v["crosscheck_pass"] else "FAIL",
                         pm(v["crosscheck_configured_difference"],
                            v["crosscheck_configured_difference_err"], 2),
                         pm(v["friction_bound_effect"], v["friction_bound_effect_err"], 2)])
    doc.table(["θ (°)", "quantity", f"saltpipe t_c/{nc}", f"LAMMPS t_c/{coarse}",
               f"LAMMPS t_c/{fine}", "difference ± SE", "allowed", "verdict",
               f"saltpipe t_c/{conf} - LAMMPS ± SE", "friction bound effect ± SE"], rows,
              "Restitution from both codes on the same shots; the last two columns: saltpipe at "
              f"its configured n_c = {conf} (its own time-step error included), and the effect of "
              "saltpipe's default bound mu max(f_n, 0) against mu |f_n| (saltpipe, same shots)")
    lw, sw = ds["lammps_wall_time"].values.sum(axis=0), float(ds["saltpipe_wall_time"].values.sum())
    doc.para(f"Head-on shot on top of a bed sphere: e_n = {g(ds['head_on_e_n_closed_form'].values, 5)} "
             f"in closed form (a free pair's effective mass would give "
             f"{g(ds['head_on_e_n_free_pair'].values, 5)}), saltpipe "
             f"{g(ds['head_on_e_n_saltpipe'].values, 5)}, LAMMPS "
             + ", ".join(f"{g(ds['head_on_e_n_lammps'].values[k], 5)} at t_c/{n}"
                         for k, n in enumerate(steps))
             + f": {'pass' if int(ds['head_on_pass'].values) else 'FAIL'}. Wall time of the "
             f"same shots: saltpipe {g(sw, 2)} s at t_c/{conf}, LAMMPS "
             + ", ".join(f"{g(lw[k], 3)} s at t_c/{n}" for k, n in enumerate(steps)) + ".")


def _pt_study(doc: Document, ds: xr.Dataset):
    doc.heading(2, "Numerical PT")
    doc.figure("figures/convergence_pt_numeric.png")
    tol, nodes = ds.attrs["default_tolerance"], ds.attrs["default_initial_nodes"]
    rows = []
    for k in range(ds.sizes["setting"]):
        method = str(ds["method"].values[k])
        default = (method == "collocation" and ds["tolerance"].values[k] == tol
                   and ds["initial_nodes"].values[k] == nodes)
        rows.append([method + (" (default)" if default else ""), str(ds["member"].values[k]),
                     g(ds["tolerance"].values[k]), str(int(ds["initial_nodes"].values[k])),
                     g(ds["hold_up_error"].values[k], 2), g(ds["flux_error"].values[k], 2),
                     g(ds["wall_time"].values[k], 2),
                     status_name(ds["status"], ds["status"].values[k], PT_STATUS_FLAGS)])
    doc.table(["method", "member", "tolerance", "initial nodes", "error of M", "error of Q",
               "wall time (s)", "status"], rows,
              "Numerical PT work-precision (results/convergence/pt_numeric.nc); errors are "
              "relative, 0 marks the reference")
    pick = ((ds["method"].values == "collocation") & (ds["tolerance"].values == tol)
            & (ds["initial_nodes"].values == nodes))
    worst = float(np.max(np.maximum(ds["hold_up_error"].values[pick],
                                    ds["flux_error"].values[pick]))) if pick.any() else np.nan
    doc.para(f"Default: collocation at tolerance {g(tol)} from {int(nodes)} initial nodes; "
             f"its largest relative error of M or Q over the members studied is {g(worst, 2)}, "
             f"at {g(float(np.max(ds['wall_time'].values[pick])) if pick.any() else np.nan, 2)}"
             " s per member.")


_KNOB_WORDS = {"steps_per_contact": "contact step (n_c per contact)",
               "flight_step": "flight step", "fluid_interval": "fluid-update interval",
               "fluid_averaging_time": "fluid moving-average time",
               "averaging_time": "averaging window", "domain_length": "domain length",
               "seeds": "number of seeds"}


def _dc_verdict(diff, err) -> str:
    if not (math.isfinite(diff) and math.isfinite(err)) or err == 0:
        return "reference"
    z = abs(diff) / err
    return (f"within its statistical error ({z:.1f} σ)" if z < 2
            else f"differs by {z:.1f} σ")


def _dc_study(doc: Document, studies: list[xr.Dataset]):
    doc.heading(2, "DC simulations")
    if not studies:
        doc.para("No DC work-precision study in this run.")
        return
    a = studies[0].attrs
    doc.figure("figures/convergence_dc.png")
    doc.para(f"Each setting is run over independent seeds at St = {g(a['St'])}, Sh = "
             f"{g(a['Sh'])} and M = {g(a['hold_up_target'])} in a reduced domain, every other "
             "setting at its default. A difference from the reference (the last setting of each knob) is a discretisation or "
             "finite-size error only where it exceeds its statistical error (seed spread).")
    summary = []
    for ds in studies:
        knob = ds.attrs["knob"]
        default = ds.attrs.get("default_value", np.nan)
        ref_q = float(ds["flux_mean"].values[-1])
        rows = []
        for k in range(ds.sizes["setting"]):
            v = float(ds["knob_value"].values[k])
            is_default = math.isclose(v, default, rel_tol=1e-12, abs_tol=1e-15)
            rows.append([g(v, 6) + (" (default)" if is_default else "")
                         + (" (reference)" if k == ds.sizes["setting"] - 1 else ""),
                         g(ds["wall_time"].values[k], 2),
                         pm(ds["flux_mean"].values[k], ds["flux_seed_err"].values[k], 4),
                         pm(ds["flux_diff"].values[k] / ref_q, ds["flux_diff_err"].values[k] / ref_q, 2),
                         pm(ds["jump_height_diff"].values[k], ds["jump_height_diff_err"].values[k], 2),
                         pm(ds["jump_length_diff"].values[k], ds["jump_length_diff_err"].values[k], 2),
                         pm(ds["momentum_balance_residual_mean"].values[k],
                            ds["momentum_balance_residual_seed_err"].values[k], 2),
                         g(ds["n_particles_mean"].values[k]),
                         status_name(ds["status"], ds["status"].values[k])])
            if is_default:
                last = k == ds.sizes["setting"] - 1
                if knob == "seeds":     # statistics, not discretisation
                    verdict = (f"statistical error of Q from {g(v)} seed(s): "
                               f"{g(100 * ds['flux_seed_err'].values[k] / ref_q, 2)} %")
                elif last:
                    verdict = "reference"
                else:
                    verdict = _dc_verdict(float(ds["flux_diff"].values[k]),
                                          float(ds["flux_diff_err"].values[k]))
                summary.append([_KNOB_WORDS.get(knob, knob), g(v, 6), g(ds["knob_value"].values[-1], 6),
                                "0 (the default is the reference)" if last else
                                pm(ds["flux_diff"].values[k] / ref_q,
                                   ds["flux_diff_err"].values[k] / ref_q, 2),
                                verdict,
                                g(ds["wall_time"].values[k], 2),
                                g(ds["wall_time"].values[-1], 2)])
        doc.table(["value", "wall time (s)", "Q", "ΔQ / Q_ref", "ΔH", "ΔL",
                   "s(0) − bed momentum rate", "particles", "status"], rows,
                  f"DC knob: {_KNOB_WORDS.get(knob, knob)} (results/convergence/dc/{knob}.nc)")
    if summary:
        doc.table(["knob", "default", "reference", "ΔQ / Q at the default", "verdict",
                   "wall time at the default (s)", "at the reference (s)"], summary,
                  "DC defaults against their references")


# --- stiff and extreme cases ---------------------------------------------------------------
def _extremes(doc: Document, robustness, pt_extremes, numerics: dict, dc_extremes,
              dcs: dict, critical):
    doc.heading(1, "Stiff and extreme cases")
    doc.para("Every case either converges or ends with a status that says why; none stops the "
             "pipeline. Columns: what was tried, how it ended, its error or its key result, "
             "and its cost.")
    rows = []
    if robustness is not None:
        for k in range(robustness.sizes["extreme_case"]):
            r = robustness.isel(extreme_case=k)
            rows.append(["impact shots", f"{r['case_label'].values} (θ = {g(r['nominal_angle'].values)}°, "
                         f"speed {g(r['shot_speed'].values)}, k_n = {g(r['k_n'].values)})",
                         str(r["outcome"].values),
                         f"dt error (n_c vs 2 n_c): e_vec {g(r['e_vec_dt_error'].values, 2)}, "
                         f"e_y {g(r['e_y_dt_error'].values, 2)}", g(r["wall_time"].values, 2)])
    if pt_extremes is not None:
        for k in range(pt_extremes.sizes["extreme_case"]):
            r = pt_extremes.isel(extreme_case=k)
            rows.append(["numerical PT", f"St = {g(r['St'].values)}, Sh = "
                         f"{g(r['shields_factor'].values, 4)} Sh_c", str(r["outcome"].values),
                         f"M at the fold {g(r['fold_hold_up'].values)}, |λ| there "
                         f"{g(r['fold_max_abs_eigenvalue'].values, 4)}; low-w end H = "
                         f"{g(r['low_end_jump_height'].values)}", g(r["wall_time"].values, 2)])
    for case, nu in numerics.items():
        w = nu["rebound_vy"].values
        if w.size == 0:
            rows.append(["numerical PT", f"{case}: the whole family", "no family",
                         str(nu.attrs.get("status_message", "")), g(nu["family_wall_time"].values, 2)])
            continue
        low = int(np.argmin(w))
        rows.append(["numerical PT", f"{case}: the fold", "converged" if int(nu.attrs.get("status", 0)) == 0
                     else str(nu.attrs.get("status_message")),
                     f"M_max = {g(nu['fold_hold_up'].values, 5)} at w = {g(nu['fold_rebound_vy'].values, 6)}; "
                     f"|λ| crosses 1 at w = {g(nu['stability_boundary_rebound_vy'].values, 6)}",
                     g(nu["family_wall_time"].values, 2)])
        rows.append(["numerical PT", f"{case}: the low-w end (w = {g(w[low], 4)})",
                     str(nu["solver_message"].values[low]) or "converged",
                     f"M = {g(nu['hold_up'].values[low], 2)}, H = {g(nu['jump_height'].values[low], 3)}, "
                     f"status {status_name(nu['status'], nu['status'].values[low])}",
                     g(nu["wall_time"].values[low], 2)])
    sh_c = None
    if critical is not None:
        sh_c = lambda St: float(np.interp(St, critical["St"].values,  # noqa: E731
                                          critical["critical_shields"].values))
    if dc_extremes is not None:
        for k in range(dc_extremes.sizes["run"]):
            r = dc_extremes.isel(run=k)
            ratio = f" = {g(float(r['Sh'].values) / sh_c(float(r['St'].values)), 3)} Sh_c" if sh_c else ""
            rows.append(["DC", f"{r['label'].values}: St = {g(r['St'].values)}, Sh = {g(r['Sh'].values)}"
                         f"{ratio}, M = {g(r['hold_up_target'].values)}, k_n = {g(r['k_n'].values)}",
                         str(r["outcome"].values),
                         f"Q = {pm(r['flux'].values, r['flux_err'].values)}, frozen "
                         f"{g(r['frozen_fraction'].values, 2)}, deposition {int(r['deposition'].values)}, "
                         f"stalls {int(r['stalls'].values)}",
                         g(r["wall_time"].values, 2)])
    for case, dc in dcs.items():
        dep = dc["deposition"].values == 1
        if not dep.any():
            rows.append(["DC", f"{case}: beyond the deposition threshold", "not reached",
                         f"largest M run {g(dc['hold_up'].values.max())}", ""])
            continue
        cost = dc["wall_time"].values / (dc["n_particles"].values * dc["end_time"].values)
        M = dc["hold_up_target"].values
        for k in np.nonzero(dep)[0]:
            under = np.nonzero(~dep & (M < M[k]))[0]
            j = int(under[np.argmax(M[under])]) if under.size else k
            rows.append(["DC", f"{case}: M = {g(dc['hold_up_target'].values[k])} (beyond the "
                         "deposition threshold)", status_name(dc["status"], dc["status"].values[k]),
                         f"frozen {g(dc['frozen_fraction'].values[k], 2)}, Q = "
                         f"{pm(dc['flux'].values[k], dc['flux_err'].values[k])}; cost per particle "
                         f"and time unit {g(cost[k] * 1e6, 3)} µs (the run below the threshold, "
                         f"M = {g(M[j])}: {g(cost[j] * 1e6, 3)} µs)",
                         g(dc["wall_time"].values[k], 2)])
    doc.table(["stage", "case", "outcome", "error or result", "wall time (s)"], rows,
              "Stiff and extreme cases (results/rebound/robustness.nc, "
              "results/convergence/pt_numeric_extremes.nc, results/pt_numeric/*.nc, "
              "results/convergence/dc_extremes.nc, results/dc/*.nc)")


# --- the DC runs' validity audit ----------------------------------------------------------
#: the audit's columns of the flagged-runs table: (variable, header, digits)
AUDIT_COLUMNS = (("contact_overlap_p99", "overlap p99 / d", 2),
                 ("contact_travel_p99", "travel p99 / d", 2), ("flights_per_particle",
                 "flights in window", 3), ("flux_drift", "drift (SE)", 2),
                 ("grid_fraction", "top / grid", 2), ("stalls", "stalls", 3),
                 ("impacts_in_law_range", "impacts in law range", 2))
#: the DC status classes by their headers (dc.results.STATUS_CLASSES)
STATUS_CLASSES = {("converged with warnings" if k == "with_warnings" else k.replace("_", " ")): v
                  for k, v in DC_STATUS_CLASSES.items()}


def _audit_section(doc: Document, dcs: dict):
    """The DC runs by status class per case, every flagged run with its checks, and each
    case's convergence check (dc_check), from results/dc/<case>.nc."""
    if not dcs or not any("check_overlap" in dc for dc in dcs.values()):
        return
    doc.heading(1, "Validity of the DC runs")
    doc.para("Every DC run is audited (dc.audit): the 99th percentile of its contacts' largest "
             "overlap over d and of its bed impacts' travel in a contact time (impact speed "
             "times t_c over d: past a few per cent the rebound depends on k_n), the mean "
             "flight times its averaging window holds, the flux's drift "
             "between the window's halves in standard errors, its highest particle over the "
             "fluid grid, and its stalls by guard. A run with a check past its warning bound is "
             "converged_with_warnings (counted as converged), past its failure bound "
             "invalid_numerics (counted as not converged). impacts in law range: the share of "
             "its bed impacts in the range the impact shots calibrated the rebound law on, which "
             "concerns the DC-PT comparison only (the DC resolves its contacts).")
    rows = []
    for case, dc in dcs.items():
        codes = dc["status"].values.astype(int)
        below = int(dc["below_threshold"]) if "below_threshold" in dc else -1
        rows.append([case, *(str(int(np.isin(codes, of).sum())) for of in STATUS_CLASSES.values()),
                     {1: "yes", 0: "no"}.get(below, "not known")
                     + (f" (Sh / Sh_c = {g(dc['shields_over_critical'].values, 3)})"
                        if "shields_over_critical" in dc else "")])
    doc.table(["case", *STATUS_CLASSES, "below the PT threshold"], rows,
              "DC runs by status class (results/dc/<case>.nc)")
    for case, dc in dcs.items():
        flagged = [k for k, code in enumerate(dc["status"].values) if int(code) != 0]
        if not flagged:
            continue
        rows = []
        for k in flagged:
            row = [g(dc["hold_up_target"].values[k]), status_name(dc["status"], dc["status"].values[k])]
            for name, _, digits in AUDIT_COLUMNS:
                row.append(g(dc[name].values[k], digits) if name in dc else "n/a")
            warned = [c for c in ("overlap", "travel", "flights", "drift", "grid", "stalls")
                      if f"check_{c}" in dc and int(dc[f"check_{c}"].values[k]) in (1, 2)]
            row.append(", ".join(warned) or "none")
            rows.append(row)
        doc.table(["M", "status", *(h for _, h, _ in AUDIT_COLUMNS), "checks flagged"], rows,
                  f"{case}: every run that is not plain converged, with its checks")
    rows = []
    for case, dc in dcs.items():
        if "check_variant" not in dc.dims:
            continue
        for k, variant in enumerate(dc["check_variant"].values):
            rows.append([case, g(dc["check_hold_up"].values), str(variant),
                         status_name(dc["check_status"], dc["check_status"].values[k]),
                         *(pm(dc[f"check_{q}_diff"].values[k], dc[f"check_{q}_diff_err"].values[k])
                           for q in ("flux", "jump_height", "jump_length"))])
    if rows:
        doc.table(["case", "M", "variant", "status", "ΔQ", "ΔH", "ΔL"], rows,
                  "Each case's convergence check (dc_check): the run at M again with a second "
                  "seed, twice n_c or twice the fluid grid's height, minus the grid's run, with "
                  "the two runs' errors in quadrature")


# --- fidelity to the paper ---------------------------------------------------------------
def _verdict(ours, paper, rel_tol, err=0.0):
    """'agrees (within x %)' or 'differs (by y %)', relative to the paper's value; a
    difference within twice our statistical error err also agrees."""
    if not (math.isfinite(ours) and math.isfinite(paper)):
        return "n/a"
    rel = abs(ours - paper) / abs(paper)
    if rel <= rel_tol:
        return f"agrees (within {100 * rel_tol:.0f} %)"
    if err and abs(ours - paper) <= 2 * err:
        return "agrees (within 2 σ)"
    return f"differs (by {100 * rel:.0f} %)"


def _row(rows: list, what: str, paper: str, ours: str, where: str, verdict: str, why: str = ""):
    """A row of the fidelity table; the explanation is kept only where the verdict differs."""
    rows.append([what, paper, ours, where, verdict, why if verdict.startswith("differs") else ""])


#: the "why they differ" of a row with no measurable cause to try
NOTHING_TRIED = "Unexplained. Tried: nothing."


def _causes(ours: float, reference: float, tried: list, rel_tol: float) -> str:
    """The "why they differ" of a fidelity row, from measurements only.

    tried: (label, variable, ours with the cause, reference with the cause) for every
    cause tried (None: that side unchanged). Each is reported with the dataset variable
    behind it and the share of the gap |ours - reference| it closes (negative: it widens
    it); a cause that brings the two within rel_tol of the reference is a measured cause,
    and with none the row says "unexplained" and lists what was tried."""
    gap = ours - reference
    parts, closing = [], []
    for label, variable, new_ours, new_ref in tried:
        new_ours = ours if new_ours is None else float(new_ours)
        new_ref = reference if new_ref is None else float(new_ref)
        if not (math.isfinite(new_ours) and math.isfinite(new_ref)):
            parts.append(f"{label} ({variable}): not available")
            continue
        shown = new_ours if new_ours != ours else new_ref
        closed = 1.0 - (new_ours - new_ref) / gap if gap else float("nan")
        share = f"{100 * closed:.0f}".replace("-0", "0") if abs(closed) >= 0.005 else "0"
        parts.append(f"{label} ({variable}): {g(shown)}, {share} % of the gap closed")
        if abs(new_ours - new_ref) <= rel_tol * abs(new_ref):
            closing.append(label)
    tried_text = "; ".join(parts) if parts else "nothing"
    if closing:
        return f"Measured cause: {' and '.join(closing)}. Tried: {tried_text}."
    return f"Unexplained. Tried: {tried_text}."


def _scenario(sensitivity, name: str, which: str) -> float:
    """Change of a fitted coefficient in the scenario comparison: the scenario whose label
    starts with `which` minus the study's own baseline (its first scenario)."""
    labels = [str(v) for v in sensitivity["scenario"].values]
    k = next((i for i, lab in enumerate(labels) if lab.startswith(which)), None)
    values = sensitivity[name + "_by_scenario"].values
    return float(values[k] - values[0]) if k is not None else float("nan")


def _law_causes(law, sensitivity, spin, name: str) -> list:
    """The causes tried for a difference of a fitted coefficient from the paper's, each as
    the change it makes to our value (applied to law.nc's coefficient)."""
    ours, paper = float(law[name].values), float(law["paper_" + name].values)
    tried = []
    if sensitivity is not None:
        other = "random" if not str(sensitivity["scenario"].values[0]).startswith("random") \
            else "regular"
        tried.append((f"{other} bed", f"sensitivity.nc {name}_by_scenario",
                      ours + _scenario(sensitivity, name, f"{other} bed"), None))
        labels = [str(v) for v in sensitivity["scenario"].values]
        alt = next((lab for lab in labels[1:] if "gamma_n" in lab and not lab.startswith(other)), None)
        if alt is not None:
            tried.append((alt.split(", ")[-1], f"sensitivity.nc {name}_by_scenario",
                          ours + _scenario(sensitivity, name, alt), None))
        if name + "_by_speed" in sensitivity:
            speeds = sensitivity["shot_speed"].values
            by_speed = sensitivity[name + "_by_speed"].values
            base = float(np.interp(float(law.attrs.get("shot_speed", speeds[0])), speeds, by_speed))
            k = int(np.argmin(np.abs(ours + by_speed - base - paper)))
            tried.append((f"shot speed {g(speeds[k])} (the sweep's closest to the paper)",
                          f"sensitivity.nc {name}_by_speed", ours + by_speed[k] - base, None))
    if spin is not None and "no_spin_" + name in spin:
        tried.append((f"incoming spin ω r/ξ_x = {g(spin.attrs['incoming_spin'])} (the DC "
                      "particles' at arrival)", f"spin_shots.nc {name} − no_spin_{name}",
                      ours + float(spin[name].values) - float(spin["no_spin_" + name].values), None))
    return tried


def _study_value(study, name: str, hold_up: float, arm: str = "stokes") -> float:
    """A quantity of the fluid-torque study at the hold-up nearest `hold_up`, in one arm."""
    if study is None or name not in study:
        return float("nan")
    da = study[name].sel(fluid_torque=arm)
    k = int(np.argmin(np.abs(da["hold_up_target"].values - hold_up)))
    return float(da.values[k])


def _fidelity(doc: Document, law, sensitivity, numerics: dict, dcs: dict, pdf_run,
              dc_studies: list, main: str, spin=None, torque=None, analytic=None):
    claims = paper_claims()
    doc.heading(1, "Fidelity to the paper")
    rows = []
    if law is not None:
        for name in ("a", "b", "a_y", "b_y"):
            ours, paper = float(law[name].values), float(law["paper_" + name].values)
            _row(rows, f"rebound law {name}", g(paper), pm(ours, law[name + "_err"].values),
                 "figure 2", _verdict(ours, paper, 0.1),
                 _causes(ours, paper, _law_causes(law, sensitivity, spin, name), 0.1))
        k90 = int(np.argmax(law["nominal_angle"].values))
        e90 = float(law["e_vec"].values[k90])
        c = claims["normal_restitution"]
        tried = [("per-shot e at 90° instead of e_vec", "law.nc e", float(law["e"].values[k90]), None)]
        if sensitivity is not None and "head_on_restitution" in sensitivity:
            one = float(sensitivity["normal_fraction"].values[0])
            tried += [
                ("a head-on shot on top of one bed sphere", "sensitivity.nc head_on_restitution",
                 float(sensitivity["head_on_restitution"].values), None),
                (f"normal shots touching one sphere only ({g(100 * one, 2)} % of them)",
                 "sensitivity.nc normal_e_vec", float(sensitivity["normal_e_vec"].values[0]), None),
                ("the law's e_n for two free spheres (Table 1's reading)",
                 "sensitivity.nc binary_normal_restitution",
                 float(sensitivity["binary_normal_restitution"].values), None)]
            k = int(np.argmax(sensitivity["nominal_angle"].values))
            labels = [str(v) for v in sensitivity["scenario"].values]
            for i, lab in enumerate(labels[1:], 1):
                tried.append((lab, "sensitivity.nc e_vec_by_scenario",
                              e90 + float(sensitivity["e_vec_by_scenario"].values[i, k]
                                          - sensitivity["e_vec_by_scenario"].values[0, k]), None))
        _row(rows, "normal restitution at 90° (e_vec)", g(c["value"]), g(e90), c["source"],
             _verdict(e90, c["value"], 0.03), _causes(e90, c["value"], tried, 0.03))
    nu = numerics.get(main)
    dc = dcs.get(main)
    if nu is not None:
        end = int(np.argmax(nu["rebound_vy"].values))
        slope_pt = float(nu["jump_length"].values[end] / nu["flight_time"].values[end])
        c7 = float(analytic["flux_per_hold_up_c7"].values) if analytic is not None else float("nan")
        _row(rows, "Q/M at M → 0: numerical PT against (C7)", g(c7), g(slope_pt),
             "appendix C, figure 14", _verdict(slope_pt, c7, 0.15), _causes(slope_pt, c7, [], 0.15))
        if dc is not None:
            k = int(np.argmin(dc["hold_up"].values))
            M_k = float(dc["hold_up_target"].values[k])
            fit = small_hold_up_slope(dc["hold_up"].values, dc["flux"].values, dc["flux_err"].values)
            slope_dc, err = fit["slope"], fit["slope_err"]
            torque_slope = _study_value(torque, "flux", M_k) / float(dc["hold_up"].values[k])
            _row(rows, f"Q/M at small M (fit Q = s M over the {fit['runs']} runs up to M = "
                 f"{g(fit['largest'], 2)}): DC against PT",
                 f"PT: {g(slope_pt)}", pm(slope_dc, err), "figure 3 ('good quantitative agreement')",
                 _verdict(slope_dc, slope_pt, 0.2, err),
                 _causes(slope_dc, slope_pt, [("fluid torque on the particles' spin",
                                               "studies/fluid_torque flux", torque_slope, None)], 0.2))
            c = claims["dc_over_pt_height_small_hold_up"]
            # "small M": the runs within SMALL_HOLD_UP_SPAN of the smallest (one run of two
            # particles is too noisy to decide), each against the stable PT at its own M
            M_all = dc["hold_up"].values
            small = M_all <= SMALL_HOLD_UP_SPAN * M_all.min()
            for name, sym in (("jump_height", "H"), ("jump_length", "L")):
                pt_at = io.stable_pt_value(nu, name, M_all[small])
                ratio = float(np.nanmean(dc[name].values[small] / pt_at))
                with_torque = float(np.nanmean(
                    [_study_value(torque, name, float(m)) for m in dc["hold_up_target"].values[small]]
                    / pt_at))
                _row(rows, f"DC {sym} / PT {sym} at small M (mean over the {int(small.sum())} runs "
                     f"within a factor {g(SMALL_HOLD_UP_SPAN)} of the smallest M)", g(c["value"]),
                     g(ratio), c["source"],
                     _verdict(ratio, c["value"], c["tolerance"]),
                     _causes(ratio, c["value"], [("fluid torque on the particles' spin",
                                                  f"studies/fluid_torque {name}", with_torque, None)],
                             c["tolerance"]))
            for name, label in (("concentration_bed", "c(0)"), ("particle_stress_bed", "s(0)")):
                if name in dc and name in nu:
                    # the smallest M whose value is known to 10 %
                    rel = dc[name + "_err"].values / np.abs(dc[name].values)
                    order = np.argsort(dc["hold_up"].values)
                    sharp = [j for j in order if rel[j] < 0.1]
                    j = int(sharp[0]) if sharp else k
                    pt_v = io.stable_pt_value(nu, name, float(dc["hold_up"].values[j]))
                    ours, err = float(dc[name].values[j]), float(dc[name + "_err"].values[j])
                    tried = [("fluid torque on the particles' spin", f"studies/fluid_torque {name}",
                              _study_value(torque, name, float(dc["hold_up_target"].values[j])), None)]
                    _row(rows, f"{label} at M = {g(dc['hold_up'].values[j], 2)} (the smallest M "
                         "known to 10 %): DC against PT", f"PT: {g(pt_v)}", pm(ours, err),
                         "figure 6 ('extremely well predicted')", _verdict(ours, pt_v, 0.25, err),
                         _causes(ours, pt_v, tried, 0.25))
            i_max = int(np.argmax(dc["flux"].values))
            dep = np.nonzero(dc["deposition"].values == 1)[0]
            first_dep = g(dc["hold_up_target"].values[dep[0]]) if dep.size else "none"
            c = claims["deposition_at_flux_maximum"]
            _row(rows, "M of the largest DC flux and first deposition", c["value"],
                 f"Q largest ({pm(dc['flux'].values[i_max], dc['flux_err'].values[i_max])}) at "
                 f"M = {g(dc['hold_up_target'].values[i_max])}; deposition flagged from "
                 f"M = {first_dep}", c["source"],
                 "agrees" if dep.size and dep[0] >= i_max else "differs", NOTHING_TRIED)
            frac = float(np.max(dc["hold_up"].values) / float(nu["fold_hold_up"].values))
            c = claims["dc_upper_branch_only"]
            _row(rows, "DC runs and the PT fold", c["value"],
                 f"largest DC M / M_fold = {g(frac)}; every DC flux above the unstable branch's",
                 c["source"], "agrees" if io.above_unstable_pt(nu, dc) else "differs", NOTHING_TRIED)
    if pdf_run is not None:
        fam = pdf_run["per_jump_family"].values
        L = pdf_run["per_jump_length"].values
        share = float(L[fam == 0].sum() / L.sum()) if L.size else np.nan
        c = claims["low_family_flux_share"]
        _row(rows, f"share of the transport (sum of L) by the low family (H < "
             f"{g(claims['family_split_height']['value'])} d) at M = {g(pdf_run['hold_up_target'].values)}",
             c["value"], f"{g(100 * share, 2)} % of it, from {g(100 * float((fam == 0).mean()), 2)} % "
             "of the jumps", c["source"] + "; figures 9-11",
             "agrees (below 10 %)" if share < 0.1 else "differs (10 % or more)", NOTHING_TRIED)
        if "per_bounce_impact_vx" in pdf_run and law is not None:
            e_dc = io.small_angle_bounces(pdf_run)["small_angle_e"]
            e_shot = _shot_e_small_angles(law)
            tried = []
            if spin is not None:
                pick = spin["nominal_angle"].values <= 5
                tried.append((f"shots arriving with the DC particles' spin (ω r/ξ_x = "
                              f"{g(spin.attrs['incoming_spin'])})", "spin_shots.nc e",
                              None, e_shot + float(np.mean(spin["e"].values[pick])
                                                   - np.mean(spin["no_spin_e"].values[pick]))))
            tried.append(("fluid torque on the particles' spin",
                          "studies/fluid_torque small_angle_e",
                          _study_value(torque, "small_angle_e",
                                       float(pdf_run["hold_up_target"].values)), None))
            _row(rows, "restitution e of DC rebounds below 5° against the impact shots",
                 f"shots: {g(e_shot)}", g(e_dc), "figure 2 (the paper: e close to 1 for the less "
                 "energetic particles, section 3.3)", _verdict(e_dc, e_shot, 0.03),
                 _causes(e_dc, e_shot, tried, 0.03))
    for ds in dc_studies:
        if ds.attrs.get("knob") == "domain_length":
            v = ds["knob_value"].values
            c = claims["domain_length_factor"]
            # the longest domain at least the paper's factor shorter than the reference
            base = np.nonzero(v <= v[-1] / c["value"] * (1 + 1e-12))[0]
            if base.size:
                k = int(base[np.argmax(v[base])])
                ref = float(ds["flux_mean"].values[-1])
                rel = float(ds["flux_diff"].values[k]) / ref
                err = float(ds["flux_diff_err"].values[k]) / ref
                _row(rows, f"effect on Q of an at least {g(c['value'])}-fold longer domain "
                     f"({g(v[k], 6)} → {g(v[-1], 6)} d)", "negligible", pm(rel, err, 2), c["source"],
                     "agrees (within 2 σ or 2 %)" if abs(rel) < max(2 * err, 0.02)
                     else "differs (beyond 2 σ and 2 %)", NOTHING_TRIED)
    doc.table(["what", "paper", "saltpipe", "where in the paper", "verdict", "why they differ"],
              rows, "The paper's stated numbers and trends beside ours. \"Why they differ\" "
              "lists every cause tried, with the dataset variable that measured it and the "
              "share of the gap it closes; a row that none closes says \"unexplained\".")


def _shot_e_small_angles(law: xr.Dataset) -> float:
    """e of the impact shots (law.nc) averaged over the nominal angles up to the DC
    bounces' small-angle bound (io.SMALL_IMPACT_ANGLE)."""
    return float(np.mean(law["e"].values[law["nominal_angle"].values <= io.SMALL_IMPACT_ANGLE]))


# --- study: the fluid torque --------------------------------------------------------------
#: "small M" for the paper's figure-5 claim: the study's runs within this factor of its smallest M
def _pooled(values, errors, counts):
    """Count-weighted mean of per-run means and its standard error."""
    v, e, n = (np.asarray(a, float) for a in (values, errors, counts))
    keep = np.isfinite(v) & (n > 0)
    if not keep.any():
        return np.nan, np.nan
    w = n[keep] / n[keep].sum()
    err = e[keep] if np.all(np.isfinite(e[keep])) else np.full(w.size, np.nan)
    return float(np.sum(w * v[keep])), float(np.sqrt(np.sum((w * err) ** 2)))


def _yes(with_torque: bool, without: bool) -> str:
    """The answer: yes or no with the torque, and whether it was so without it too."""
    return ("yes" if with_torque else "no") + (" (so it was without the torque too)" if without
                                               else "")


def _frozen(arm: xr.Dataset, k: int) -> str:
    if "frozen_fraction" not in arm:
        return "n/a"
    text = g(arm["frozen_fraction"].values[k], 2)
    return text + (" (deposition)" if int(arm["deposition"].values[k]) == 1 else "")


def _switch_arms(ds: xr.Dataset) -> tuple[list[str], dict]:
    """A switch study's arms: (their labels, baseline first; {label: the arm's rows})."""
    key = next(d for d in ds["hold_up"].dims if d != "hold_up_target")
    labels = [str(a) for a in ds[key].values]
    return labels, {a: ds.sel({key: a}) for a in labels}


def _switch_table(doc: Document, ds: xr.Dataset, labels: list[str], arm: dict, what: str):
    """Q, H, L of both arms and the stable PT per M, with the flux change and its error."""
    rows = []
    for k, m in enumerate(ds["hold_up_target"].values):
        row = [g(m)]
        for q in ("flux", "jump_height", "jump_length"):
            row += [pm(arm[a][q].values[k], arm[a][q + "_err"].values[k]) for a in labels]
            row.append(g(ds["pt_stable_" + q].values[k]))
        row.append(pm(ds["flux_change"].values[k], ds["flux_change_err"].values[k])
                   + (" (changed)" if int(ds["flux_changed"].values[k]) else ""))
        row += [status_name(arm[a]["status"], arm[a]["status"].values[k]) + _frozen_note(arm[a], k)
                for a in labels]
        row += [g(arm[a]["wall_time"].values[k], 2) for a in labels]
        rows.append(row)
    doc.table(["M"] + [f"{q} {a}" for q in ("Q", "H", "L") for a in (*labels, "PT")]
              + ["ΔQ"] + [f"status {a}" for a in labels] + [f"wall time {a} (s)" for a in labels],
              rows, f"Flux and jump size {what}, the stable PT, the flux change ΔQ = "
              f"Q_{labels[1]} − Q_{labels[0]} ± its standard error (changed: beyond "
              f"{g(ds.attrs.get('flux_change_errors', 2))} of them), each run's status and cost")


def _frozen_note(arm: xr.Dataset, k: int) -> str:
    return " (deposition)" if int(arm["deposition"].values[k]) == 1 else ""


def _random_bed_section(doc: Document, ds: xr.Dataset):
    """The random-bed study (results/studies/random_bed/<case>.nc): Q, H, L on both beds
    and the impact-speed PDFs' two families (peaks, means, the high family's share): do the
    bimodal PDFs survive a bed of random sizes, as the paper says?"""
    doc.heading(1, "Study: a random bed under the DC runs")
    labels, arm = _switch_arms(ds)
    doc.figure("figures/study_random_bed.png")
    doc.para(f"The paper (section 3.3) says its bimodal PDFs survive a bed of random sizes. The "
             f"case {case_label(ds)}: its DC runs on the "
             "regular bed (the grid's) and the same runs, with the same seeds, on a random bed "
             "(dc.bed_variant = random: the bed section's polydispersity), with the rebound law "
             "of the PT left as it is (fitted on the regular bed).")
    _switch_table(doc, ds, labels, arm, "on the regular and the random bed")
    rows, verdicts = [], []
    split = g(ds.attrs.get("family_split_height", 15))
    for k, m in enumerate(ds["hold_up_target"].values):
        row = [g(m)]
        for a in labels:
            r = arm[a]
            row += [g(r["impact_speed_peak_high"].values[k]), g(r["impact_speed_peak_low"].values[k]),
                    g(r["impact_speed_mean_high"].values[k]), g(r["impact_speed_mean_low"].values[k]),
                    g(100 * r["high_family_fraction"].values[k], 2) + " %"]
        rows.append(row)
        high, low = (float(arm[labels[1]][f"impact_speed_peak_{f}"].values[k]) for f in ("high", "low"))
        # (NaN, a family without jumps, fails the test)
        verdicts.append(f"M = {g(m)}: " + (f"two families with peaks a factor {g(high / low, 2)} apart"
                                           if high > 2 * low else "no two separate peaks"))
    doc.table(["M"] + [f"{q} {a}" for a in labels for q in
                       (f"peak H ≥ {split} d", f"peak H < {split} d", "mean H ≥", "mean H <",
                        "high family")], rows,
              "Impact speeds of the two jump families (peak: the largest bin of the family's "
              "PDF, 40 bins uniform in log speed; mean over the family's jumps; the share of "
              "jumps in the high family), on both beds")
    doc.para("On the random bed: " + "; ".join(verdicts) + " (two families: both peaks exist and "
             "the high family's is more than twice the low family's).")
    if "bounce_e_y" in ds:
        base, other = arm[labels[0]], arm[labels[1]]
        parts = []
        for k, m in enumerate(ds["hold_up_target"].values):
            e0, e1 = (float(r["bounce_e_y"].values[k]) for r in (base, other))
            parts.append(
                f"M = {g(m)}: e_y = {g(e1)} ± {g(other['bounce_e_y_err'].values[k], 2)} on the "
                f"{labels[1]} bed against {g(e0)} ± {g(base['bounce_e_y_err'].values[k], 2)} on the "
                f"{labels[0]} ({g(100 * (e1 / e0 - 1), 2)} %), at mean impact angles of "
                f"{g(other['bounce_impact_angle'].values[k])} and "
                f"{g(base['bounce_impact_angle'].values[k])} deg; H "
                f"{g(base['jump_height'].values[k])} → {g(other['jump_height'].values[k])} d, Q "
                f"{g(base['flux'].values[k])} → {g(other['flux'].values[k])}")
        doc.para("Where Q and H differ, the cause is the bed's own rebound: a DC run bounces on "
                 "its bed's spheres (the Table 1 contacts), not through the law fitted on the "
                 "regular bed, and on the random bed the larger spheres stand up to "
                 "polydispersity × d above their neighbours and send grazing impacts up more "
                 "steeply. The vertical restitution of the runs' bounces (mean ξ+_y over mean "
                 "|ξ-_y|, every impact angle): " + "; ".join(parts) + ".")


def _collisions_section(doc: Document, ds: xr.Dataset):
    """The collisions study (results/studies/collisions/<case>.nc): Q, H, L without and with
    binary collisions, the collision rate and the fraction of jumps with one, and the M
    from which collisions change Q beyond its statistical error."""
    doc.heading(1, "Study: collisions between moving particles")
    labels, arm = _switch_arms(ds)
    doc.figure("figures/study_collisions.png")
    doc.para(f"The paper's DC particles do not interact above the bed. The case "
             f"{case_label(ds)}: its DC grid's runs (none) "
             "and the same runs, with the same seeds, with binary collisions between moving "
             "particles (dc.collisions = binary: the contact law of Table 1 for the pair; "
             f"{ds.attrs.get('switched_settings', 'dc.collisions = binary')}). The "
             "domain is two-dimensional, as the paper's: every pair is coplanar, so the collision "
             "rate is that of a monolayer, higher than in a three-dimensional bed.")
    _switch_table(doc, ds, labels, arm, "without and with collisions")
    b = arm[labels[1]]
    rows = [[g(m), g(b["collision_rate"].values[k]),
             g(100 * b["collision_jump_fraction"].values[k], 2) + " %",
             g(b["jump_count"].values[k])] for k, m in enumerate(ds["hold_up_target"].values)]
    doc.table(["M", "collisions per particle and time unit", "jumps with a collision",
               "jumps in the window"], rows,
              "Collision statistics of the binary runs (each collision counts for both particles)")
    start = float(ds["flux_changed_from"])
    lost = [g(m) for m, q in zip(ds["hold_up_target"].values, b["flux"].values) if not np.isfinite(q)]
    runaway = [g(m) for m, code in zip(ds["hold_up_target"].values, b["status"].values)
               if status_name(b["status"], code) == "runaway"]
    doc.para("Collisions change Q by more than two standard errors of the difference, or leave "
             "no steady state, "
             + (f"from M = {g(start)} on (every larger M of the study too)" if np.isfinite(start)
                else "at no M of the study from which on every larger M too")
             + "; at the M where they do not, |ΔQ| stays within the runs' statistical error. "
             + (f"Runs with collisions flagged runaway (a particle launched above the fluid grid, "
                f"dc.grid_height, where the unbounded linear U accelerates it further): M = "
                f"{', '.join(runaway)}" + (f"; without a steady flux at all: M = {', '.join(lost)}"
                                           if lost else "") + "." if runaway else
                "No run with collisions ran away."))


def _fluid_torque_section(doc: Document, ds: xr.Dataset, law: xr.Dataset | None = None):
    """The fluid-torque study (results/studies/fluid_torque/<case>.nc): a table per M of
    both arms and the stable numerical PT, and computed answers to three questions: does
    the torque bring the DC H and L to the paper's "roughly half" of the PT's at small M,
    the DC restitution at small impact angles onto the impact shots' (law.nc), and s(0)
    onto the PT's?"""
    doc.heading(1, "Study: the fluid torque on the spin")
    angle = float(ds.attrs.get("small_impact_angle", io.SMALL_IMPACT_ANGLE))
    M = ds["hold_up_target"].values
    arms = [str(a) for a in ds["fluid_torque"].values]
    arm = {a: ds.sel(fluid_torque=a) for a in arms}
    none, stokes = arm["none"], arm["stokes"]
    doc.figure("figures/study_fluid_torque.png")
    doc.para(f"Eq. (2.13) has no fluid torque: a DC particle keeps the spin of its last rebound "
             "through its flight. With dc.fluid_torque = stokes the spin relaxes towards half "
             "the fluid vorticity, dω/dt = −(10/3) C_D (ω + U′/2), at the rate "
             f"{g(ds.attrs.get('spin_relaxation_rate', np.nan))} per time unit. The case "
             f"St = {g(ds.attrs.get('St'))}, Sh = {g(ds.attrs.get('Sh'))}: its DC grid's runs "
             "(none) and the same runs, with the same seeds, with the torque (stokes); the PT is "
             "the stable numerical branch at each run's hold-up.")
    rows = []
    for k, m in enumerate(M):
        row = [g(m)]
        for q in ("flux", "jump_height", "jump_length"):
            row += [pm(arm[a][q].values[k], arm[a][q + "_err"].values[k]) for a in ("none", "stokes")]
            row.append(g(ds["pt_stable_" + q].values[k]))
        rows.append(row)
    doc.table(["M"] + [f"{q} {a}" for q in ("Q", "H", "L") for a in ("none", "stokes", "PT")], rows,
              "Flux and jump size without and with the fluid torque, and the stable PT "
              "(results/studies/fluid_torque/*.nc)")
    e_shot = _shot_e_small_angles(law) if law is not None else np.nan
    rows = []
    for k, m in enumerate(M):
        rows.append([g(m)]
                    + [pm(arm[a]["small_angle_e"].values[k], arm[a]["small_angle_e_err"].values[k], 4)
                       + f" ({int(arm[a]['small_angle_bounces'].values[k])})" for a in ("none", "stokes")]
                    + [g(e_shot, 4), g(ds["pt_stable_e"].values[k], 4)]
                    + [g(arm[a]["small_angle_impact_spin"].values[k]) for a in ("none", "stokes")]
                    + [pm(arm[a]["particle_stress_bed"].values[k],
                          arm[a]["particle_stress_bed_err"].values[k]) for a in ("none", "stokes")]
                    + [g(ds["pt_stable_particle_stress_bed"].values[k])]
                    + [_frozen(arm[a], k) for a in ("none", "stokes")]
                    + [g(arm[a]["wall_time"].values[k], 2) for a in ("none", "stokes")])
    doc.table(["M", f"e (< {g(angle)}°) none (bounces)", "stokes (bounces)",
               f"e of the shots (≤ {g(angle)}°)", "e of the PT's law", "ω r / ξ_x at arrival none",
               "stokes", "s(0) none", "stokes", "PT", "frozen on the bed none", "stokes",
               "wall time none (s)", "stokes (s)"], rows,
              f"Rebounds at small impact angles, spin at arrival (median over the bounces below "
              f"{g(angle)}°; −1: rolling), particle shear stress at the bed, the fraction of the "
              "hold-up frozen at rest (deposition: flagged beyond dc.deposition_fraction) and cost")
    # 1. H and L at small M against "roughly half" of the PT's (figure 5)
    claim = paper_claims()["dc_over_pt_height_small_hold_up"]
    small = (M <= SMALL_HOLD_UP_SPAN * M.min()) if M.size else np.zeros(0, bool)
    ratio = {a: {q: float(np.nanmean(arm[a][q].values[small] / ds["pt_stable_" + q].values[small]))
                 if small.any() else np.nan for q in ("jump_height", "jump_length")} for a in arms}
    verdict = {a: {q: _verdict(ratio[a][q], claim["value"], claim["tolerance"]) for q in ratio[a]}
               for a in arms}
    half = all(v.startswith("agrees") for v in verdict["stokes"].values())
    was = all(v.startswith("agrees") for v in verdict["none"].values())
    answers = [["Does the torque bring the DC H and L to 'roughly half' of the PT's at small M "
                "(the paper's claim, figure 5)?", _yes(half, was),
                f"DC/PT at M ≤ {g(SMALL_HOLD_UP_SPAN * M.min() if M.size else np.nan)} "
                f"({int(small.sum())} runs), mean of the ratios: H {g(ratio['stokes']['jump_height'])}, "
                f"L {g(ratio['stokes']['jump_length'])} with the torque; H "
                f"{g(ratio['none']['jump_height'])}, L {g(ratio['none']['jump_length'])} without; "
                f"'roughly half' taken as {g(claim['value'])} within 30 %: with the torque H "
                f"{verdict['stokes']['jump_height']}, L {verdict['stokes']['jump_length']}"]]
    # 2. the restitution at small angles against the impact shots'
    pooled = {a: _pooled(arm[a]["small_angle_e"].values, arm[a]["small_angle_e_err"].values,
                         arm[a]["small_angle_bounces"].values) for a in arms}
    v_e = {a: _verdict(pooled[a][0], e_shot, 0.03) for a in arms}
    spins = {a: arm[a]["small_angle_impact_spin"].values for a in arms}
    answers.append([f"Does it bring the DC rebounds below {g(angle)}° onto the shot law?",
                    _yes(v_e["stokes"].startswith("agrees"), v_e["none"].startswith("agrees")),
                    f"e of the DC bounces below {g(angle)}° (all M, weighted by their count): "
                    f"{pm(*pooled['stokes'], 4)} with the torque, {pm(*pooled['none'], 4)} without, "
                    f"against {g(e_shot, 4)} for the shots at ≤ {g(angle)}° (within 3 %: "
                    f"{v_e['stokes']} with the torque, {v_e['none']} without); median spin at "
                    f"arrival ω r / ξ_x {g(np.nanmin(spins['stokes']), 2)} to "
                    f"{g(np.nanmax(spins['stokes']), 2)} with the torque, "
                    f"{g(np.nanmin(spins['none']), 2)} to {g(np.nanmax(spins['none']), 2)} without"])
    # 3. s(0) against the PT's
    pt_s = ds["pt_stable_particle_stress_bed"].values
    known = np.isfinite(pt_s)
    agree, dev = {}, {}
    for a in arms:
        v, e = arm[a]["particle_stress_bed"].values, arm[a]["particle_stress_bed_err"].values
        agree[a] = [_verdict(float(v[k]), float(pt_s[k]), 0.25, float(e[k])).startswith("agrees")
                    for k in np.nonzero(known)[0]]
        dev[a] = float(np.mean(np.abs(v[known] / pt_s[known] - 1))) if known.any() else np.nan
    onto = bool(known.any()) and all(agree["stokes"])
    answers.append(["Does it bring s(0) onto the PT's?",
                    _yes(onto, bool(known.any()) and all(agree["none"])),
                    f"s(0) within 25 % or 2 σ of the stable PT at {sum(agree['stokes'])} of "
                    f"{int(known.sum())} hold-ups with the torque, {sum(agree['none'])} without; "
                    f"mean |s(0)/s_PT(0) − 1| {g(100 * dev['stokes'], 2)} % with it, "
                    f"{g(100 * dev['none'], 2)} % without"])
    doc.table(["question", "answer", "the numbers"], answers,
              "The fluid torque's effect, computed from the study's file (and law.nc)")
    cost = {a: float(np.nansum(arm[a]["wall_time"].values)) for a in arms}
    doc.para(f"Cost: the runs with the torque took {g(cost['stokes'], 3)} s in all, the same runs "
             f"without it {g(cost['none'], 3)} s ({g(cost['stokes'] / cost['none'], 3)} times), "
             "wall time of the simulation on one core.")


def _threshold_section(doc: Document, ds: xr.Dataset, grid: xr.Dataset | None = None):
    """The threshold study (results/studies/threshold/<case>.nc): the bisection step by
    step, M_c +- error against the PT fold M_max and the fixed grid's deposition flags
    (results/dc/<case>.nc), the M of the largest Q, and the study's cost."""
    doc.heading(1, "Study: the onset of deposition")
    doc.figure("figures/study_threshold.png")
    case = case_label(ds)
    threshold = float(ds.attrs.get("deposition_fraction", np.nan))
    doc.para(f"{case}: a bisection in M between {g(ds.attrs.get('initial_bracket_lower'))} and "
             f"{g(ds.attrs.get('initial_bracket_upper'))}. At each midpoint, "
             f"{int(ds.attrs.get('seeds', 0))} runs (replicates, each its own seed) give the seed "
             f"mean of the frozen fraction; it is decided against dc.deposition_fraction = "
             f"{g(threshold)} only when it differs by more than "
             f"{g(ds.attrs.get('decision_sigmas', 2))} standard errors, otherwise more seeds up to "
             f"{int(ds.attrs.get('max_seeds', 0))}; the bisection stops when the bracket's "
             f"half-width is within {g(ds.attrs.get('tolerance'))} of its midpoint, or after "
             f"{int(ds.attrs.get('max_steps', 0))} steps. Initial state: "
             f"{ds.attrs.get('initial_state', 'n/a')}.")
    rows = []
    for k, step in enumerate(ds["bisection_step"].values):
        rows.append([str(int(step)), g(ds["step_hold_up"].values[k]),
                     str(int(ds["step_seeds"].values[k])),
                     pm(ds["step_frozen_fraction"].values[k], ds["step_frozen_fraction_err"].values[k]),
                     status_name(ds["step_decision"], ds["step_decision"].values[k]),
                     f"[{g(ds['bracket_lower'].values[k])}, {g(ds['bracket_upper'].values[k])}]"])
    doc.table(["step", "M", "seeds", "frozen fraction (seed mean ± SE)", "decision",
               "bracket after"], rows, "The bisection step by step (results/studies/threshold/*.nc)")
    m_c, m_c_err = float(ds["critical_hold_up"]), float(ds["critical_hold_up_err"])
    fold = float(ds["pt_fold_hold_up"])
    outcome = status_name(ds["threshold_outcome"], ds["threshold_outcome"].values)
    flagged = []
    if grid is not None and "deposition" in grid:
        flagged = [float(m) for m, d in zip(grid["hold_up_target"].values, grid["deposition"].values)
                   if int(d) == 1]
    clear = ([float(m) for m, d in zip(grid["hold_up_target"].values, grid["deposition"].values)
              if int(d) == 0] if grid is not None and "deposition" in grid else [])
    first = min(flagged) if flagged else np.nan
    below = max([m for m in clear if not np.isfinite(first) or m < first], default=np.nan)
    inside = np.isfinite(first) and (not np.isfinite(below) or below <= m_c + m_c_err) \
        and m_c - m_c_err <= first
    rows = [["onset of deposition M_c", pm(m_c, m_c_err), f"bisection: {outcome}"],
            ["fold of the numerical PT M_max", g(fold, 4),
             f"M_c / M_max = {g(m_c / fold if fold else np.nan)}; "
             + ("below the fold" if m_c + m_c_err < fold else
                "above the fold" if m_c - m_c_err > fold else "at the fold, within the error")],
            ["fixed grid: first run flagged as deposition",
             g(first) if np.isfinite(first) else "none",
             (f"the grid brackets the onset in [{g(below)}, {g(first)}]; M_c "
              + ("agrees with it" if inside else "differs from it")) if np.isfinite(first)
             else "no grid run deposits"],
            ["M of the largest Q", pm(ds["largest_flux_hold_up"], ds["largest_flux_hold_up_err"]),
             f"quadratic fit in ln M through {int(ds['point_in_fit'].values.sum())} points: "
             f"{status_name(ds['flux_fit_status'], ds['flux_fit_status'].values)}; Q there "
             f"{g(ds['largest_flux'])}"]]
    doc.table(["quantity", "value", "against"], rows,
              "The onset M_c against the PT fold and the fixed grid's deposition flags "
              "(results/dc/<case>.nc), and the M of the largest Q")
    cost = float(np.nansum(ds["wall_time"].values))
    doc.para(f"Cost: {ds.sizes['threshold_run']} runs in {ds.sizes['bisection_step']} steps, "
             f"{g(cost, 3)} s of simulation wall time on one core in all (the runs' wall_time).")


def case_label(ds: xr.Dataset) -> str:
    return f"St = {g(ds.attrs.get('St'))}, Sh = {g(ds.attrs.get('Sh'))}"


def _discretisation_errors(pt_conv: xr.Dataset | None) -> dict:
    """{"hold_up", "flux"}: the numerical PT's largest relative error of M and of Q at its
    default collocation settings over the members of its work-precision study
    (results/convergence/pt_numeric.nc; NaN without it)."""
    if pt_conv is None:
        return {"hold_up": np.nan, "flux": np.nan}
    pick = ((pt_conv["method"].values == "collocation")
            & (pt_conv["tolerance"].values == pt_conv.attrs["default_tolerance"])
            & (pt_conv["initial_nodes"].values == pt_conv.attrs["default_initial_nodes"]))
    return {q: float(np.max(pt_conv[f"{q}_error"].values[pick])) if pick.any() else np.nan
            for q in ("hold_up", "flux")}


def _all_or_none(count: int, total: int) -> str:
    """The answer to "is it larger?" asked of `total` quantities, `count` of which are:
    yes (all), no (none), partly (some), n/a (no quantity)."""
    return "n/a" if total == 0 else "yes" if count == total else "no" if count == 0 else "partly"


def _law_uncertainty_section(doc: Document, ds: xr.Dataset, pt_conv: xr.Dataset | None = None):
    """The rebound law's uncertainty through the PT (results/studies/law_uncertainty/<case>.nc):
    per quantity the fitted law's value, the spread over the law's bootstrap samples, the
    paper's law and the PT's discretisation error (results/convergence/pt_numeric.nc), and
    computed answers: is the law's statistical uncertainty larger than the discretisation
    error, and than the difference between the fitted and the paper's law?"""
    doc.heading(1, "Study: the rebound law's uncertainty through the PT")
    doc.figure("figures/study_law_uncertainty.png")
    St, K = float(ds.attrs.get("St", np.nan)), int(ds.sizes["sample"])
    ok = ds["status"].values == 0
    doc.para(f"The fitted rebound law's bootstrap (law.nc rebound_law_samples): the first {K} "
             f"samples, each solved like the fitted law and the paper's, through the numerical PT "
             f"of St = {g(St)}, Sh = {g(ds.attrs.get('Sh'))} (its pt_numeric settings) and the "
             f"analytical Sh_c(St); {int(ok.sum())} of the {K} families converged. The spread is "
             "the samples' standard deviation σ and their 2.5-97.5 % range; the discretisation "
             "error is the numerical PT's largest relative error of M and of Q at its default "
             "settings (its work-precision study).")
    disc = _discretisation_errors(pt_conv)
    rows, kept = [], {}

    def add(label, name, scale=1.0, error=np.nan, k=None):
        pick = (lambda v: v) if k is None else (lambda v: v[k])
        fitted = float(pick(ds[f"fitted_{name}"].values)) * scale
        paper = float(pick(ds[f"paper_{name}"].values)) * scale
        std = float(pick(ds[f"{name}_std"].values)) * scale
        low, high = (float(pick(ds[f"{name}_{q}"].values)) * scale for q in ("q025", "q975"))
        kept[label] = {"std": std / abs(fitted), "paper": (paper - fitted) / abs(fitted),
                       "error": error}
        rows.append([label, g(fitted, 5), f"{g(std, 2)} ({g(100 * std / abs(fitted), 2)} %)",
                     f"{g(low, 5)} to {g(high, 5)}", f"{g(paper, 5)} ({pct(paper / fitted - 1)})",
                     g(abs(paper - fitted) / std, 2) if std > 0 else "n/a",
                     "n/a" if not math.isfinite(error) else g(error, 2)])

    add("M_max (numerical PT)", "fold_hold_up", error=disc["hold_up"])
    add("Q at the fold", "fold_flux", error=disc["flux"])
    for k, m in enumerate(ds["compared_hold_up"].values):
        add(f"Q at M = {g(m)} (stable branch)", "flux_at_hold_up", error=disc["flux"], k=k)
    threshold = f"Sh_c St² (analytical, St = {g(St)})"
    add(threshold, "case_critical_shields", scale=St ** 2)
    doc.table(["quantity", "fitted law", "σ over the samples (relative)", "samples, 2.5-97.5 %",
               "paper's law (relative to the fitted)", "|paper − fitted| / σ",
               "discretisation error (relative)"], rows,
              f"The rebound law's statistical uncertainty through the PT ({K} bootstrap samples; "
              "results/studies/law_uncertainty/*.nc and results/convergence/pt_numeric.nc)")
    numeric = [label for label, v in kept.items() if math.isfinite(v["error"])]
    above = [label for label in numeric if kept[label]["std"] > kept[label]["error"]]
    ratios = [kept[label]["std"] / kept[label]["error"] for label in numeric
              if kept[label]["error"] > 0]
    below = [label for label, v in kept.items() if v["std"] < abs(v["paper"])]
    answers = [
        ["Is the law's statistical uncertainty larger than the PT's discretisation error?",
         _all_or_none(len(above), len(numeric)),
         f"σ above the discretisation error for {len(above)} of the {len(numeric)} numerical-PT "
         f"quantities; σ of M_max {g(kept['M_max (numerical PT)']['std'], 2)} against "
         f"{g(disc['hold_up'], 2)}, σ of Q at the fold {g(kept['Q at the fold']['std'], 2)} "
         f"against {g(disc['flux'], 2)} (relative)" + (f"; σ / error from {g(min(ratios), 2)} to "
                                             f"{g(max(ratios), 2)}" if ratios else "")],
        ["Is it larger than the difference between the fitted and the paper's law?",
         _all_or_none(len(kept) - len(below), len(kept)),
         f"|paper − fitted| above σ for {len(below)} of the {len(kept)} quantities: M_max "
         f"{pct(kept['M_max (numerical PT)']['paper'])} against σ "
         f"{g(100 * kept['M_max (numerical PT)']['std'], 2)} %, Sh_c St² "
         f"{pct(kept[threshold]['paper'])} against σ {g(100 * kept[threshold]['std'], 2)} %"],
    ]
    doc.table(["question", "answer", "the numbers"], answers,
              "The rebound law's uncertainty against the PT's other errors, computed from the "
              "study's file and the PT work-precision study")
    doc.para(f"Cost: {g(float(np.nansum(ds['wall_time'].values)), 3)} s for the {K} samples "
             f"({g(float(np.nanmean(ds['wall_time'].values)), 3)} s per sample: one family of "
             "the case's pt_numeric members through its fold, the stable branch at the compared "
             f"hold-ups and Sh_c at {ds.sizes['threshold_St']} St), "
             f"{g(float(ds['fitted_wall_time']) + float(ds['paper_wall_time']), 3)} s for the "
             "fitted and the paper's law.")


# --- cost --------------------------------------------------------------------------------
def _span_text(span, digits: int = 3) -> str:
    low, high = span
    if not math.isfinite(low):
        return "none"
    return g(low, digits) if low == high else f"{g(low, digits)}–{g(high, digits)}"


def _sweep_section(doc: Document, ds: xr.Dataset):
    """The sweep as one result (results/sweep.nc): every case in two tables, the three
    figures, and the four answers of saltpipe.sweep_answers with their numbers."""
    doc.heading(1, "Sweep")
    n = ds.sizes["case"]
    doc.para(f"{n} cases (results/sweep.nc; saltpipe.open_sweep reads it on the sweep's axes). "
             "Q/M at small M: the DC's fit Q = s M through the origin over its runs within a "
             f"factor {g(SMALL_HOLD_UP_SPAN)} of the grid's least M, the numerical PT's limit "
             "M → 0 (its stable branch's member of largest rebound velocity), and the "
             "small-M law (C7) of Appendix C with its large-β form (C8), β of (C5), all with the "
             "fitted rebound law. Sh_c: the numerical PT's transport threshold.")
    names = [str(c) for c in ds["case"].values]
    classes = sweep_answers.departure_class(ds)
    rows = []
    for k, case in enumerate(names):
        v = {name: ds[name].values[k] for name in ds.data_vars if ds[name].dims == ("case",)}
        rows.append([case, g(v["shields_over_critical"]), g(v["beta_c5"]), g(v["critical_shields_numeric"]),
                     g(v["fold_hold_up"]), pm(v["dc_flux_per_hold_up"], v["dc_flux_per_hold_up_err"]),
                     f"{int(v['dc_slope_runs'])}", g(v["flux_per_hold_up_stable_end"]),
                     g(v["flux_per_hold_up_c7"]), g(v["flux_per_hold_up_c8"]),
                     g(v["small_hold_up"], 2),
                     g(v["dc_small_flux"] / v["pt_small_flux"]) if v["pt_small_flux"] > 0 else "n/a",
                     g(v["dc_small_jump_height"] / v["pt_small_jump_height"])
                     if v["pt_small_jump_height"] > 0 else "n/a",
                     g(v["dc_max_flux_hold_up_over_fold"], 2), g(v["dc_deposition_hold_up"], 2)])
    doc.table(["case", "Sh/Sh_c", "β", "Sh_c", "M_max", "Q/M DC", "runs fitted", "Q/M PT",
               "(C7)", "(C8)", "least M", "Q DC/PT", "H DC/PT", "M of max Q / M_max",
               "first M deposited"], rows,
              "Every case: thresholds, fold, Q/M at small M, DC against the stable PT at the "
              "grid's least M, and the DC's maximum (results/sweep.nc)")
    rows = []
    for k, case in enumerate(names):
        v = {name: ds[name].values[k] for name in ds.data_vars if ds[name].dims == ("case",)}
        rows.append([case, status_name(ds["dc_small_status"], v["dc_small_status"]),
                     f"{int(v['dc_small_checks_failed'])}",
                     "/".join(str(int(v[f"dc_runs_{c}"])) for c in DC_STATUS_CLASSES),
                     g(v["dc_worst_overlap_p99"], 2), g(v["dc_worst_travel_p99"], 2),
                     g(v["dc_impacts_in_law_range"], 2),
                     status_name(ds["pt_small_in_law_range"], v["pt_small_in_law_range"]),
                     f"{int(v['dc_check_departures'])}",
                     classes[k] or ("below the PT threshold" if v["below_threshold"] == 1
                                    else "no DC runs")])
    doc.table(["case", "least-M run", "its checks failed", "runs converged/with warnings/not",
               "worst overlap p99 / d", "worst travel p99 / d", "impacts in law range",
               "PT impact at least M", "check departures", "class"], rows,
              "The validity audit summarised per case, and the class each case falls in")
    for name in ("sweep_scaling", "sweep_map", "sweep_flux"):
        doc.figure(f"figures/{name}.png")
    agreed = sweep_answers.agreement(ds)
    tol = 100 * agreed["tolerance"]
    comparable = int(agreed["cases"].sum())
    lines = []
    for key, what in (("c7", "(C7)"), ("pt", "the numerical PT's")):
        a = agreed[key]
        lines.append(f"with {what}: {int(a['agrees'].sum())} of {comparable} cases agree "
                     f"(St {_span_text(a['St'])}, Sh/Sh_c {_span_text(a['Sh_over_critical'])}, "
                     f"β {_span_text(a['beta'])}); the least β of a departing case is "
                     f"{g(a['first_departure_beta'])}")
    doc.heading(2, "Answers")
    doc.para(f"1. Over which St, Sh/Sh_c and β does the DC's Q/M agree within {tol:.0f} % (or "
             f"within two standard errors)? Of the {comparable} cases above the threshold with DC "
             "runs, " + "; ".join(lines) + ".")
    dep = sweep_answers.departures(ds, agreed)
    counts = ", ".join(f"{c}: {dep['counts'][c]}" for c in sweep_answers.DEPARTURE_CLASSES)
    each = "; ".join(f"{case} {cls} (DC/(C7) {g(r7)}, DC/PT {g(rp)}"
                     + (", every DC run in the deposition regime: past dc.deposition_fraction "
                        "of its hold-up frozen on the bed" if deposited else "") + ")"
                     for case, (cls, r7, rp, deposited) in dep["cases"].items())
    doc.para("2. Where it departs, why? Each departing case in one class: DC numerics (its "
             "least-M run failed an audit check or did not converge, or its convergence check "
             "departs by more than 3 σ and 10 %), PT law extrapolated (the stable PT member at "
             "that M impacts outside the impact shots' calibrated range), both, or neither (the "
             f"model's physics as far as the checks can tell). {len(dep['cases'])} cases depart "
             f"({counts}): " + (each or "none") + ".")
    claim = paper_claims()["dc_over_pt_height_small_hold_up"]
    top = sweep_answers.largest_beta(ds, claim)
    if top is None:
        doc.para("3. At the largest β: no case above the threshold has DC runs.")
    else:
        def words(r):
            return (f"{r['case']} (β {g(r['beta'])}, Sh/Sh_c {g(r['Sh_over_critical'])}, "
                    f"M {g(r['hold_up'], 2)}, class {r['class']}): Q_DC/Q_PT "
                    f"{pm(r['Q'], r['Q_err'])}, H_DC/H_PT {pm(r['H'], r['H_err'])} — "
                    + ("within" if r["half"] else "not within") +
                    f" the paper's 'roughly half' ({g(claim['value'])} within "
                    f"{100 * claim['tolerance']:.0f} %)")
        trusted = top["trusted"]
        doc.para("3. At the largest β reached, at the grid's least M: " + words(top["largest"])
                 + ". At the largest β whose DC passes its checks: "
                 + (words(trusted) if trusted is not None else "none") + ".")
    below = sweep_answers.below_threshold(ds)
    if not below:
        doc.para("4. Transport below the PT threshold: no case below it has DC runs.")
    else:
        doc.para("4. Does the DC carry a flux below the PT threshold? " + "; ".join(
            f"{b['case']} at Sh/Sh_c {g(b['Sh_over_critical'])}: "
            + ("yes" if b["transport"] else "no sustained transport")
            + f", {b['saltating']} of {b['runs']} runs keep a flux without deposition, "
            f"Q/M {pm(b['slope'], b['slope_err'])} (least-M run {b['status']})" for b in below) + ".")


def read_benchmarks(paths, logs=None) -> dict[str, list[tuple[str, float, float, float]]]:
    """{rule: [(job, wall s, max RSS MB, numba compile s)]} from Snakemake benchmark files
    named benchmarks/out/<rule>/<job>.tsv (missing files are skipped); the compile time is
    the one the job's log reports (logs: {benchmark file: log file}; saltpipe.timing), NaN
    where there is no log or no such line."""
    logs = {str(k): v for k, v in (logs or {}).items()}
    out: dict[str, list] = {}
    for p in map(Path, paths):
        if not p.exists():
            continue
        lines = p.read_text().splitlines()
        if len(lines) < 2:
            continue
        head = lines[0].split("\t")
        vals = lines[-1].split("\t")
        row = dict(zip(head, vals))
        parts = list(p.parts[p.parts.index("out") + 1:] if "out" in p.parts else p.parts[-1:])
        parts[-1] = parts[-1][: -len(".tsv")] if parts[-1].endswith(".tsv") else parts[-1]
        rule, job = parts[0], "/".join(parts[1:])

        def num(key):
            try:
                return float(row.get(key, "nan"))
            except ValueError:
                return float("nan")

        compile_s = math.nan
        log_file = logs.get(str(p))
        if log_file and Path(log_file).exists():
            found = parse_compile_time(Path(log_file).read_text(errors="replace"))
            compile_s = math.nan if found is None else found
        out.setdefault(rule, []).append((job, num("s"), num("max_rss"), compile_s))
    return out


def _study_costs(doc: Document, benchmarks: dict, sizes: dict):
    """sizes: study_sizes.study_sizes of the run's datasets (rule -> what sets its size)."""
    rows = [[rule, str(len(benchmarks[rule])), g(sum(j[1] for j in benchmarks[rule]), 3), why]
            for rule, why in sizes.items() if rule in benchmarks]
    if rows:
        doc.table(["study", "jobs", "wall time, sum (s)", "why this size"], rows,
                  "What each study and check beyond the paper's figures costs (from the table "
                  "above), and what sets its size: the fewest settings, members and seeds that "
                  "still measure each order or difference with its error bar")


def _compile_time(jobs) -> tuple[float, int, int]:
    """(numba compile seconds the jobs' logs report, jobs that compiled for more than
    0.05 s, jobs with a known compile time)."""
    known = [j[3] for j in jobs if not math.isnan(j[3])]
    return sum(known), sum(1 for c in known if c > 0.05), len(known)


def total_cost(benchmarks: dict) -> tuple[float, float, int]:
    """(wall time of every job summed, of which numba compilation, number of jobs)."""
    jobs = [j for rule in benchmarks.values() for j in rule]
    return sum(j[1] for j in jobs), _compile_time(jobs)[0], len(jobs)


def _cost(doc: Document, benchmarks: dict, sizes: dict | None = None):
    doc.heading(1, "Cost of the reproduction")
    if not benchmarks:
        doc.para("No benchmark files found.")
        return
    rows = []
    for rule in sorted(benchmarks, key=lambda r: -sum(j[1] for j in benchmarks[r])):
        jobs = benchmarks[rule]
        slow = max(jobs, key=lambda j: j[1])
        seconds, compiled, known = _compile_time(jobs)
        rows.append([rule, str(len(jobs)), g(sum(j[1] for j in jobs), 3),
                     f"{g(seconds, 3)} ({compiled} of {len(jobs)} jobs)" if known else "",
                     g(slow[1], 3) + (f" ({slow[0]})" if slow[0] else ""),
                     g(max(j[2] for j in jobs), 3)])
    total, total_compile, count = total_cost(benchmarks)
    rows.append(["all", str(count), g(total, 3), g(total_compile, 3), "", ""])
    doc.table(["rule", "jobs", "wall time, sum (s)", "of which numba compilation (s)",
               "slowest job (s)", "max RSS (MB)"], rows,
              "Wall time of every job of the last run of each rule, from Snakemake's benchmark "
              "files (benchmarks/out/<rule>/...); jobs run side by side on the cores given, so "
              "the reproduction's wall time is about the sum divided by the cores. The compile "
              "column is the numba compilation each job's log reports (functions compiled, "
              "not loaded from numba's cache; the jobs that compiled for more than 0.05 s "
              "are counted): part of the job's wall time, never of a stored wall_time")
    _study_costs(doc, benchmarks, study_sizes.study_sizes({}) if sizes is None else sizes)


# --- summary ------------------------------------------------------------------------------
#: the first word of a verdict -> how the summary counts it (other verdicts, such as
#: "reference" or a statistical error, are not checks)
VERDICT_WORDS = {"agrees": "agree", "within": "agree", "pass": "pass", "differs": "differ",
                 "FAIL": "fail", "n/a": "n/a", "yes": "yes", "no": "no"}


def verdict_counts(doc: Document) -> list[list[str]]:
    """[section, counts] for every section of doc (its heading, and its subsection's) with a
    table of verdicts (a column "verdict" or "answer": VERDICT_WORDS) or of outcomes (a
    column "outcome": the status names, up to a colon), in the order of the sections."""
    counts: dict[str, dict[str, int]] = {}
    section = ""
    for block in doc.blocks:
        if block[0] == "h":
            section = block[2] if block[1] == 1 else section.split(": ")[0] + ": " + block[2]
        if block[0] != "table":
            continue
        table = block[1]
        for column in ("verdict", "answer", "outcome"):
            if column not in table.header:
                continue
            k = table.header.index(column)
            for row in table.rows:
                text = row[k].strip()
                word = (text.split(":")[0] if column == "outcome"
                        else VERDICT_WORDS.get(text.split(" ")[0] if text else ""))
                if word:
                    key = section + ("" if column != "outcome" else ", outcomes")
                    counts.setdefault(key, {})
                    counts[key][word] = counts[key].get(word, 0) + 1
    return [[key, ", ".join(f"{n} {word}" for word, n in found.items())]
            for key, found in counts.items()]


def _headline(nu, analytic, critical, dc, main_case: str, law_study=None) -> list[list[str]]:
    """The main case's headline numbers: [quantity, value, where it comes from]; with the
    law-uncertainty study, the rebound law's 95 % ranges of M_max and Sh_c St^2."""
    rows = []
    numeric = f"results/pt_numeric/{main_case}.nc"
    if nu is not None and nu.sizes.get("rebound_vy", 0):
        sh_c = float(nu["critical_shields"].values)
        rows += [["fold of the numerical PT: largest hold-up M_max",
                  g(nu["fold_hold_up"].values, 4), f"{numeric} fold_hold_up"],
                 ["flux Q at the fold", g(nu["fold_flux"].values, 4), f"{numeric} fold_flux"],
                 ["critical Shields number Sh_c (numerical PT)",
                  f"{g(sh_c, 4)}; Sh = {g(float(nu.attrs['Sh']) / sh_c, 3)} Sh_c",
                  f"{numeric} critical_shields"]]
    if law_study is not None:
        St2 = float(law_study.attrs["St"]) ** 2
        where = f"results/studies/law_uncertainty/{main_case}.nc"
        for label, name, scale in (("M_max", "fold_hold_up", 1.0),
                                   ("Sh_c St² (analytical)", "case_critical_shields", St2)):
            rows.append([f"{label}: the rebound law's 95 % range ({law_study.sizes['sample']} "
                         "bootstrap fits), fitted law, paper's law",
                         f"{g(float(law_study[name + '_q025']) * scale, 4)} to "
                         f"{g(float(law_study[name + '_q975']) * scale, 4)}; "
                         f"{g(float(law_study['fitted_' + name]) * scale, 4)}; "
                         f"{g(float(law_study['paper_' + name]) * scale, 4)}", f"{where} {name}_*"])
    if analytic is not None and "fold_hold_up" in analytic:
        rows.append(["fold of the analytical PT: M_max, Q there",
                     f"{g(analytic['fold_hold_up'].values, 4)}, "
                     f"{g(analytic['fold_flux'].values, 4)}",
                     f"results/pt_analytic/{main_case}.nc"])
    if critical is not None and nu is not None:
        ok = critical["status"].values == 0
        St = float(nu.attrs["St"])
        rows.append([f"critical Shields number Sh_c (analytical PT, St = {g(St)})",
                     g(np.interp(St, critical["St"].values[ok],
                                 critical["critical_shields"].values[ok]), 4),
                     "results/pt_analytic/critical_shields.nc"])
    if dc is not None and nu is not None and "profile_hold_up" in nu:
        target = dc["hold_up_target"].values
        for m in nu["profile_hold_up"].values:
            k = int(np.argmin(np.abs(np.log(target / m)))) if target.size else None
            if k is None or abs(np.log(target[k] / m)) > np.log(1.5):
                continue
            pt = io.stable_pt_value(nu, "flux", float(dc["hold_up"].values[k]))
            rows.append([f"DC flux Q at M = {g(target[k])} (a profile hold-up, "
                         "pt_numeric.profile_hold_ups)",
                         f"{pm(dc['flux'].values[k], dc['flux_err'].values[k])} "
                         f"({status_name(dc['status'], dc['status'].values[k])}); stable "
                         f"numerical PT {g(pt)}", f"results/dc/{main_case}.nc flux"])
    return rows


def _summary(doc: Document, at: int, headline: list, benchmarks: dict):
    """The summary, inserted at block `at` of doc once the sections are written: the
    verdicts counted, the main case's headline numbers, the total cost."""
    summary = Document(doc.title)
    summary.heading(1, "Summary")
    summary.table(["section", "verdicts"], verdict_counts(doc),
                  "The report's checks counted by verdict (each in its section below)")
    if headline:
        summary.table(["main case", "value", "from"], headline, "Headline numbers of the main case")
    if benchmarks:
        total, compiled, count = total_cost(benchmarks)
        summary.para(f"Total cost: {count} jobs, {g(total, 3)} s of wall time summed over the "
                     f"jobs (numba compilation included: {g(compiled, 3)} s of it), from "
                     "Snakemake's benchmark files.")
    doc.blocks[at:at] = summary.blocks


# --- the whole report ---------------------------------------------------------------------
def build(paths: dict, main_case: str, out_dir) -> Path:
    """Write out_dir/index.html, out_dir/index.md and out_dir/figures/*.png from the
    outputs in `paths` (its keys: _report_inputs in workflow/rules/common.smk). Returns the
    HTML path."""
    out_dir = Path(out_dir)
    law = _open(paths.get("law"))
    numerics = {c: io.open_dataset(p) for c, p in paths.get("numeric", {}).items()}
    dcs = {c: io.open_dataset(p) for c, p in paths.get("dc", {}).items()}
    dc_studies = [io.open_dataset(p) for p in paths.get("dc_convergence", [])]
    pt_conv = _open(paths.get("pt_convergence"))
    some = law or pt_conv or next(iter(numerics.values()), None)
    doc = Document("saltpipe: accuracy, cost and robustness report",
                   captions=read_captions(paths.get("captions", [])))
    doc.para("Valance & Berzi (J. Fluid Mech. 2022), saltation over rigid bumpy beds in viscous "
             "shearing flows, reproduced by saltpipe. Built from " +
             (_provenance_line(some) if some is not None else "the pipeline's outputs") +
             f"; main case {main_case}. Every number below is read from the pipeline's "
             "netCDF outputs or Snakemake's benchmark files.")
    summary_at = len(doc.blocks)
    critical = _open(paths.get("critical_shields"))
    analytic = _open(paths.get("analytic"))
    doc.heading(1, "Error against run time")
    _shot_study(doc, _open(paths.get("shot_convergence")))
    if pt_conv is not None:
        _pt_study(doc, pt_conv)
    _dc_study(doc, dc_studies)
    _extremes(doc, _open(paths.get("robustness")), _open(paths.get("pt_extremes")), numerics,
              _open(paths.get("dc_extremes")), dcs, critical)
    _audit_section(doc, dcs)
    if paths.get("lammps"):
        _lammps_section(doc, io.open_dataset(paths["lammps"]))
    _fidelity(doc, law, _open(paths.get("sensitivity")), numerics, dcs, _open(paths.get("pdf_run")),
              dc_studies, main_case, _open(paths.get("spin_shots")), _open(paths.get("fluid_torque")),
              analytic)
    if paths.get("fluid_torque"):
        _fluid_torque_section(doc, io.open_dataset(paths["fluid_torque"]), law)
    if paths.get("random_bed"):
        _random_bed_section(doc, io.open_dataset(paths["random_bed"]))
    if paths.get("collisions"):
        _collisions_section(doc, io.open_dataset(paths["collisions"]))
    if paths.get("threshold"):
        _threshold_section(doc, io.open_dataset(paths["threshold"]),
                           dcs.get(Path(paths["threshold"]).stem))   # (the case's grid)
    law_study = _open(paths.get("law_uncertainty"))
    if law_study is not None:
        _law_uncertainty_section(doc, law_study, pt_conv)
    if paths.get("sweep"):
        _sweep_section(doc, io.open_dataset(paths["sweep"]))
    benchmarks = read_benchmarks(paths.get("benchmarks", []), paths.get("benchmark_logs"))
    _cost(doc, benchmarks, study_sizes.study_sizes({
        "shot_convergence": _open(paths.get("shot_convergence")),
        "sensitivity": _open(paths.get("sensitivity")), "robustness": _open(paths.get("robustness")),
        "pt_convergence": pt_conv, "pt_extremes": _open(paths.get("pt_extremes")),
        "dc_convergence": dc_studies[0] if dc_studies else None,
        "dc_extremes": _open(paths.get("dc_extremes"))}))
    doc.heading(1, "Figures of the paper")
    for p in sorted(paths.get("paper_figures", [])):
        doc.figure(f"figures/{Path(p).name}")
    _summary(doc, summary_at, _headline(numerics.get(main_case), analytic, critical,
                                        dcs.get(main_case), main_case, law_study), benchmarks)
    # write: figures first, then the two pages atomically
    fig_dir = out_dir / "figures"
    fig_dir.mkdir(parents=True, exist_ok=True)
    for p in list(paths.get("figures", [])) + list(paths.get("paper_figures", [])):
        if Path(p).exists():
            shutil.copyfile(p, fig_dir / Path(p).name)
    for name, text in (("index.md", doc.markdown()), ("index.html", doc.html(out_dir))):
        target = out_dir / name
        tmp = target.with_name(f".{name}.tmp{os.getpid()}")
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, target)
    return out_dir / "index.html"
