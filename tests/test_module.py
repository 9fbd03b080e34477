"""saltpipe as a Snakemake module of another workflow (docs/users-guide.md, "saltpipe as a
module"): `module saltpipe: snakefile: ...; config: ...` with `use rule * from saltpipe as
saltpipe_*` plans the same jobs as the workflow itself with the same config."""
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = str(Path(sys.executable).with_name("snakemake"))

OUTER = """
configfile: "{config}"

module saltpipe:
    snakefile: "{snakefile}"
    config: config

use rule * from saltpipe as saltpipe_*

rule all:
    input:
        rules.saltpipe_all.input,
    default_target: True
"""


def job_counts(*args, cwd) -> dict[str, int]:
    """{rule: jobs} of a dry run's job table."""
    run = subprocess.run([SNAKEMAKE, "-n", "--cores", "2", *args], cwd=cwd,
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    table = run.stdout.split("Job stats:", 1)[1].split("\n\n", 1)[0]
    return {m[1]: int(m[2]) for m in re.finditer(r"^(\w+)\s+(\d+)$", table, re.M)
            if m[1] != "total"}


def test_saltpipe_as_a_module_plans_the_workflows_jobs(tmp_path):
    config = ROOT / "config" / "ci.yaml"
    (tmp_path / "Snakefile").write_text(OUTER.format(config=config,
                                                     snakefile=ROOT / "Snakefile"))
    outer = job_counts(cwd=tmp_path)
    own = job_counts("-s", str(ROOT / "Snakefile"), "--directory", str(tmp_path / "own"),
                     "--configfile", str(config), cwd=tmp_path)
    assert len(own) > 20
    assert outer.pop("all") == 1 and own.pop("all") == 1
    assert outer == {f"saltpipe_{rule}": n for rule, n in own.items()}
