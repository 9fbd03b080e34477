""".ci/snakemake-lint: `snakemake --lint` fails CI on every finding but the missing conda
environment of a rule, and on output that is not a finding; tried on small workflows."""
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / ".ci" / "snakemake-lint"

#: a rule with a log and a script, as saltpipe's are: its one finding is the accepted one
PLAIN_RULE = '''
rule plain:
    output: "out.txt"
    log: "logs/plain.log"
    script: "plain.py"
'''


def lint(tmp_path, snakefile_text, **files):
    """.ci/snakemake-lint on a Snakefile of snakefile_text (and files beside it)."""
    for name, text in files.items():
        (tmp_path / name).write_text(text)
    (tmp_path / "Snakefile").write_text(snakefile_text)
    return subprocess.run([sys.executable, str(SCRIPT), "-s", str(tmp_path / "Snakefile"),
                           "--directory", str(tmp_path)], capture_output=True, text=True,
                          timeout=120)


def test_the_missing_conda_environment_alone_passes(tmp_path):
    run = lint(tmp_path, PLAIN_RULE)
    assert run.returncode == 0, run.stdout
    assert "0 finding(s) to fix; 1 accepted" in run.stdout


def test_a_workflow_without_findings_passes(tmp_path):
    run = lint(tmp_path, 'rule all:\n    input: []\n')
    assert run.returncode == 0 and "no finding" in run.stdout, run.stdout


def test_every_other_finding_fails_and_is_named(tmp_path):
    helpers = 'def out_name():\n    return "other.txt"\n\n\nrule other:\n    output: out_name()\n' \
              '    script: "other.py"\n'
    run = lint(tmp_path, 'include: "helpers.smk"\n' + PLAIN_RULE, **{"helpers.smk": helpers})
    assert run.returncode == 1, run.stdout
    assert "helpers.smk: Mixed rules and functions in same snakefile." in run.stdout
    assert "rule other (" in run.stdout and ": No log directive defined" in run.stdout
    assert "2 finding(s) to fix; 2 accepted" in run.stdout


def test_output_that_is_not_a_finding_fails(tmp_path):
    run = lint(tmp_path, 'import sys\nsys.stderr.write("saltpipe: a bad config\\n")\nsys.exit(1)\n')
    assert run.returncode == 1
    assert "not a lint finding: 'saltpipe: a bad config'" in run.stdout
