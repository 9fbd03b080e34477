"""The documentation stays true: the variable table is generated, the examples run."""
import subprocess
import sys
from pathlib import Path

import pytest

from saltpipe.io import variables_markdown

ROOT = Path(__file__).resolve().parents[1]


def test_docs_variables_md_is_what_the_generator_writes():
    committed = (ROOT / "docs" / "variables.md").read_text()
    assert committed == variables_markdown(), "regenerate it: python docs/make_variables.py"


def test_the_q_against_m_example_plots_a_dc_case_beside_its_numerical_pt(tmp_path):
    import numpy as np

    from saltpipe import io

    attrs = {"St": 100.0, "Sh": 0.05}
    w = np.linspace(1, 10, 7)
    pt = io.make_dataset({"hold_up": ("rebound_vy", w * 1e-3), "flux": ("rebound_vy", w * 1e-2),
                          "stable": ("rebound_vy", (w > 4).astype(np.int8))},
                         {"rebound_vy": w}, "numerical PT", {}, attrs)
    m = np.array([1e-3, 4e-3])
    dc = io.make_dataset({"hold_up": ("hold_up_target", m), "flux": ("hold_up_target", 10 * m),
                          "flux_err": ("hold_up_target", m)},
                         {"hold_up_target": m}, "DC", {}, attrs)
    io.write_netcdf(pt, tmp_path / "pt.nc")
    io.write_netcdf(dc, tmp_path / "dc.nc")
    run = subprocess.run([sys.executable, str(ROOT / "docs" / "examples" / "q_against_m.py"),
                          str(tmp_path / "dc.nc"), str(tmp_path / "pt.nc"), str(tmp_path / "q.png")],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert (tmp_path / "q.png").stat().st_size > 0


def test_the_users_guide_opens_a_sweep_as_one_object(sweep_results):
    """The code of the guide's "A sweep as one object" runs, in the folder above a results
    folder whose stability files stack and whose families do not."""
    guide = (ROOT / "docs" / "users-guide.md").read_text()
    section = guide.split("### A sweep as one object", 1)[1].split("\n## ", 1)[0]
    code = section.split("```python\n", 1)[1].split("```", 1)[0]
    run = subprocess.run([sys.executable, "-c", code], cwd=sweep_results.parent,
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert "St60_Sh0.05" in run.stdout and "St100_Sh0.05" in run.stdout


def test_the_repository_stands_alone():
    """README, docs, docstrings and configs point to docs/, never to files outside the
    repository (the paper's errata and the output contract live in docs/)."""
    outside = ("../shared", "ERRATA", "OUTPUTS.md", "NUMERICS.md")
    files = [ROOT / "README.md", *(ROOT / "docs").rglob("*.md"), *(ROOT / "src").rglob("*.py"),
             *(ROOT / "workflow").rglob("*.py"), *(ROOT / "workflow").rglob("*.smk"),
             *(ROOT / "config").rglob("*.yaml")]
    found = [f"{p.relative_to(ROOT)}: {word}" for p in files for word in outside
             if word in p.read_text(encoding="utf-8")]
    assert not found, found


def test_the_citation_file_cites_the_paper_and_this_release():
    """CITATION.cff's version is the last release, tag vX.Y.Z, from which setuptools-scm
    derives this tree's version (X.Y.Z, or X.Y.Z.postN.devM+g<commit> after it)."""
    import tomllib

    import yaml
    from packaging.version import Version

    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert cff["cff-version"] == "1.2.0" and cff["type"] == "software"
    assert cff["license"] == project["license"] == "MIT"
    released = subprocess.run(["git", "describe", "--tags", "--abbrev=0", "--match", "v*"],
                              cwd=ROOT, capture_output=True, text=True)
    if released.returncode != 0:
        pytest.skip("no release tag vX.Y.Z in this clone (git fetch --tags): no version to "
                    "hold CITATION.cff to")
    version = subprocess.run([sys.executable, "-m", "setuptools_scm"], cwd=ROOT, check=True,
                             capture_output=True, text=True).stdout.strip()
    assert released.stdout.strip() == f"v{Version(version).base_version}"
    assert Version(version).base_version == cff["version"], (
        f"CITATION.cff cites {cff['version']}, this tree's version is {version}: a clone "
        "without the release's tag (git fetch --tags), or a new release to cite")
    paper = cff["preferred-citation"]
    assert [a["family-names"] for a in paper["authors"]] == ["Valance", "Berzi"]
    assert paper["journal"] == "Journal of Fluid Mechanics" and paper["year"] == 2022
