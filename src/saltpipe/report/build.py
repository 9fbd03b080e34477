"""The whole report: its sections in order, from the outputs a run of the report rule gives
it, written to index.html, index.md and figures/."""
from __future__ import annotations

import shutil
from pathlib import Path

import xarray as xr

from .. import io, study_sizes
from .cost import cost_section, read_benchmarks
from .document import Document, read_captions
from .sections_convergence import dc_study, pt_study, shot_study
from .sections_fidelity import fidelity_section
from .sections_lammps import lammps_section
from .sections_law_uncertainty import law_uncertainty_section
from .sections_robustness import audit_section, extremes_section
from .sections_sweep import sweep_section
from .sections_switches import collisions_section, fluid_torque_section, random_bed_section
from .sections_threshold import threshold_section
from .summary import headline_rows, insert_summary


def _open(path, kind: str):
    """The pipeline file of `kind` at path, checked (io.read_pipeline_file); None if the
    report was given no such file."""
    return io.read_pipeline_file(path, kind) if path and Path(path).exists() else None


def _provenance_line(ds: xr.Dataset) -> str:
    return (f"saltpipe {ds.attrs.get('saltpipe_version', '?')}, git commit "
            f"{ds.attrs.get('git_commit', '?')}")


def build(paths: dict, main_case: str, out_dir) -> Path:
    """Write out_dir/index.html, out_dir/index.md and out_dir/figures/*.png from the
    outputs in `paths` (its keys: _report_inputs in workflow/rules/common.smk). Returns the
    HTML path."""
    out_dir = Path(out_dir)
    law = _open(paths.get("law"), "rebound_law")
    numerics = {c: io.read_pipeline_file(p, "pt_numeric")
                for c, p in paths.get("numeric", {}).items()}
    dcs = {c: io.read_pipeline_file(p, "dc_case") for c, p in paths.get("dc", {}).items()}
    dc_studies = [io.read_pipeline_file(p, "dc_convergence")
                  for p in paths.get("dc_convergence", [])]
    pt_conv = _open(paths.get("pt_convergence"), "pt_convergence")
    # (each file opened once: the sections and the study sizes read the same Datasets)
    shot_conv = _open(paths.get("shot_convergence"), "shot_convergence")
    sensitivity = _open(paths.get("sensitivity"), "shot_sensitivity")
    robustness = _open(paths.get("robustness"), "shot_robustness")
    pt_extremes = _open(paths.get("pt_extremes"), "pt_extremes")
    dc_extremes = _open(paths.get("dc_extremes"), "dc_extremes")
    fluid_torque = (io.read_pipeline_file(paths["fluid_torque"], "switch_study")
                    if paths.get("fluid_torque") else None)
    some = law or pt_conv or next(iter(numerics.values()), None)
    doc = Document("saltpipe: accuracy, cost and robustness report",
                   captions=read_captions(paths.get("captions", [])))
    doc.para("Valance & Berzi (J. Fluid Mech. 2022), saltation over rigid bumpy beds in viscous "
             "shearing flows, reproduced by saltpipe. Built from " +
             (_provenance_line(some) if some is not None else "the pipeline's outputs") +
             f"; main case {main_case}. Every number below is read from the pipeline's "
             "netCDF outputs or Snakemake's benchmark files.")
    summary_at = len(doc.blocks)
    critical = _open(paths.get("critical_shields"), "critical_shields")
    analytic = _open(paths.get("analytic"), "pt_analytic")
    doc.heading(1, "Error against run time")
    shot_study(doc, shot_conv)
    if pt_conv is not None:
        pt_study(doc, pt_conv)
    dc_study(doc, dc_studies)
    extremes_section(doc, robustness, pt_extremes, numerics, dc_extremes, dcs, critical)
    audit_section(doc, dcs)
    if paths.get("lammps"):
        lammps_section(doc, io.read_pipeline_file(paths["lammps"], "lammps_verification"))
    fidelity_section(doc, law, sensitivity, numerics, dcs, _open(paths.get("pdf_run"), "dc_run"),
                     dc_studies, main_case, _open(paths.get("spin_shots"), "spin_shots"),
                     fluid_torque, analytic)
    if fluid_torque is not None:
        fluid_torque_section(doc, fluid_torque, law)
    if paths.get("random_bed"):
        random_bed_section(doc, io.read_pipeline_file(paths["random_bed"], "switch_study"))
    if paths.get("collisions"):
        collisions_section(doc, io.read_pipeline_file(paths["collisions"], "switch_study"))
    if paths.get("threshold"):
        threshold_section(doc, io.read_pipeline_file(paths["threshold"], "threshold_study"),
                          dcs.get(Path(paths["threshold"]).stem))   # (the case's grid)
    law_study = _open(paths.get("law_uncertainty"), "law_uncertainty")
    if law_study is not None:
        law_uncertainty_section(doc, law_study, pt_conv)
    if paths.get("sweep"):
        sweep_section(doc, io.read_pipeline_file(paths["sweep"], "sweep"))
    benchmarks = read_benchmarks(paths.get("benchmarks", []), paths.get("benchmark_logs"))
    cost_section(doc, benchmarks, study_sizes.study_sizes({
        "shot_convergence": shot_conv, "sensitivity": sensitivity, "robustness": robustness,
        "pt_convergence": pt_conv, "pt_extremes": pt_extremes,
        "dc_convergence": dc_studies[0] if dc_studies else None, "dc_extremes": dc_extremes}))
    doc.heading(1, "Figures of the paper")
    for p in sorted(paths.get("paper_figures", [])):
        doc.figure(f"figures/{Path(p).name}")
    insert_summary(doc, summary_at, headline_rows(numerics.get(main_case), analytic, critical,
                                                  dcs.get(main_case), main_case, law_study),
                   benchmarks)
    # write: figures first, then the two pages atomically
    fig_dir = out_dir / "figures"
    fig_dir.mkdir(parents=True, exist_ok=True)
    for p in list(paths.get("figures", [])) + list(paths.get("paper_figures", [])):
        if Path(p).exists():
            shutil.copyfile(p, fig_dir / Path(p).name)
    for name, text in (("index.md", doc.markdown()), ("index.html", doc.html(out_dir))):
        io.write_text_atomic(out_dir / name, text)
    return out_dir / "index.html"
