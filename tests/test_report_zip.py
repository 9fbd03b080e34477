""".ci/check-report-zip: Snakemake's report of a run holds every figure of the run and the
accuracy report, each with its caption file's text; a missing figure, a figure listed but
not stored, or another caption is reported and fails the check. The zips are made here in
the layout of `snakemake --report x.zip` (report/report.html listing its results as the
JSON of `var results`, the files under report/data/raw/)."""
import json
import subprocess
import sys
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / ".ci" / "check-report-zip"
CAPTIONS = ROOT / "workflow" / "report"


def caption_html(name):
    """A caption as Snakemake's report holds it: docutils' HTML of the caption file."""
    from docutils.core import publish_parts

    return publish_parts((CAPTIONS / f"{name}.rst").read_text(), writer="html")["body"]


def make_zip(path, entries: dict, stored=None):
    """A report zip listing entries {result path: caption HTML}; stored: the results whose
    file is in the zip (default all)."""
    listed = {}
    with zipfile.ZipFile(path, "w") as zf:
        for k, (result, caption) in enumerate(entries.items()):
            uri = f"data/raw/{k:016x}/{Path(result).name}"
            listed[result] = {"name": Path(result).name, "caption": caption, "data_uri": uri}
            if stored is None or result in stored:
                zf.writestr(f"report/{uri}", b"x")
        zf.writestr("report/report.html",
                    f"<html><script>\n    var results = {json.dumps(listed)};\n</script></html>")
    return path


def check(archive, results):
    return subprocess.run([sys.executable, str(SCRIPT), str(archive), str(results)],
                          capture_output=True, text=True, timeout=60)


def test_a_report_with_every_figure_and_caption_passes_and_one_without_fails(tmp_path):
    results = tmp_path / "results"
    (results / "figures").mkdir(parents=True)
    for name in ("fig02", "convergence_dc"):
        (results / "figures" / f"{name}.png").write_bytes(b"png")
    full = {"results/figures/fig02.png": caption_html("fig02"),
            "results/figures/convergence_dc.png": caption_html("convergence_dc"),
            "results/report/index.html": caption_html("accuracy_report")}
    run = check(make_zip(tmp_path / "ok.zip", full), results)
    assert run.returncode == 0, run.stdout + run.stderr

    missing = {k: v for k, v in full.items() if "convergence_dc" not in k}
    run = check(make_zip(tmp_path / "missing.zip", missing), results)
    assert run.returncode == 1
    assert "results/figures/convergence_dc.png: not in the report" in run.stdout

    wrong = {**full, "results/figures/fig02.png": caption_html("fig03")}
    run = check(make_zip(tmp_path / "wrong.zip", wrong), results)
    assert run.returncode == 1
    assert "results/figures/fig02.png: its caption is not the text of workflow/report/fig02.rst" \
        in run.stdout

    unstored = make_zip(tmp_path / "unstored.zip", full, stored={"results/figures/fig02.png"})
    run = check(unstored, results)
    assert run.returncode == 1 and "results/report/index.html: listed, but data/raw/" in run.stdout
