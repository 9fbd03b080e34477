"""`saltpipe check` and `saltpipe run` (what `make reproduce` calls), run as a user runs
them: every config mistake of issue 29 (class 1) ends with saltpipe's message naming the
file and line, or the --config entry, before Snakemake starts; a stale lock (class 3) is
explained. Most cases run in-process through cli.main, a few as subprocesses."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

from saltpipe import cli
from saltpipe.launcher import run as launcher_run

ROOT = Path(__file__).resolve().parents[1]
CI = (ROOT / "config" / "ci.yaml").read_text()
DC_LINE = CI[:CI.index("\ndc:")].count("\n") + 2

# files, the arguments after the command, what the message must hold
CASES = {
    "syntax": ({"a.yaml": "contact:\n  k_n: 1.0e+7\n   mu: 0.5\n"}, ["--configfile", "a.yaml"],
               ["a.yaml:3:", "\n       mu: 0.5\n"]),
    "tab": ({"a.yaml": "contact:\n\tk_n: 1.0e+7\n"}, ["--configfile", "a.yaml"], ["a.yaml:2:1:"]),
    "empty": ({"a.yaml": "# nothing yet\n"}, ["--configfile", "a.yaml"],
              ["a.yaml: holds only comments"]),
    "latin-1": ({"a.yaml": b"# caf\xe9\n" + CI.encode()}, ["--configfile", "a.yaml"],
                ["a.yaml:1:6: byte 0xe9"]),
    "yte": ({"a.yaml": "__use_yte__: true\n" + CI.replace("  dpi: 100\n", "  dpi: ?1 / 0\n")},
            ["--configfile", "a.yaml"], ["ZeroDivisionError", "figures.dpi"]),
    "dotted --config": ({}, ["--configfile", str(ROOT / "config" / "ci.yaml"),
                             "--config", "figures.dpi=0"], ["'figures.dpi'", "figures={dpi: 0}"]),
    "missing": ({}, ["--configfile", "nope.yaml"], ["nope.yaml: cannot be read (no such file)"]),
    "directory": ({"conf/x": ""}, ["--configfile", "conf"], ["conf: cannot be read (a directory"]),
    "two dc sections": ({"a.yaml": CI + "dc:\n  seed: 12\n"}, ["--configfile", "a.yaml"],
                        [f"at line {DC_LINE} and line {CI.count(chr(10)) + 1}"]),
    "value": ({}, ["--configfile", str(ROOT / "config" / "ci.yaml"), "--config",
                   "figures={dpi: 0}"], ["figures.dpi = 0"]),
}


def _files(where: Path, files: dict) -> None:
    for name, text in files.items():
        path = where / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_bytes(text if isinstance(text, bytes) else text.encode())


@pytest.fixture
def no_exec(monkeypatch):
    """os.execv recorded, not done (the launcher's last step)."""
    calls = []
    monkeypatch.setattr(launcher_run.os, "execv", lambda exe, argv: calls.append(argv))
    return calls


@pytest.mark.parametrize("command", ["run", "check"])
@pytest.mark.parametrize("name", sorted(CASES))
def test_a_bad_config_is_named_before_snakemake_starts(tmp_path, monkeypatch, capsys, no_exec,
                                                       command, name):
    files, args, words = CASES[name]
    _files(tmp_path, files)
    monkeypatch.chdir(tmp_path)
    if command == "check":   # saltpipe check FILE ... --config ...
        args = [a for a in args if a != "--configfile"]
    assert cli.main([command, *args]) == 1
    err = capsys.readouterr().err
    assert err.startswith("saltpipe: ") and "Traceback" not in err
    assert all(w in err for w in words), err
    assert no_exec == []


def test_a_good_config_goes_to_snakemake_unchanged(tmp_path, monkeypatch, capsys, no_exec):
    monkeypatch.chdir(tmp_path)
    args = ["--cores", "2", "-n", "--configfile", str(ROOT / "config" / "ci.yaml"), "all",
            "--config", "figures={dpi: 50}"]
    # (Snakemake's argparse reads "all" as a second config file, as this launcher does)
    assert cli.main(["run", *args]) == 1 and "all: cannot be read" in capsys.readouterr().err
    args.remove("all")
    assert cli.main(["run", *args]) == 0              # (execv recorded, not done)
    assert no_exec == [[sys.executable, "-m", "snakemake", *args]]
    assert cli.main(["check"]) == 0                    # config/config.yaml, the default
    assert capsys.readouterr().out.startswith(f"ok: {ROOT / 'config' / 'config.yaml'}: 3 cases")


@pytest.mark.parametrize("argv", [
    ["--cores", "2", "--configfile", "a.yaml", "b.yaml", "all"],
    ["--configfile", "a.yaml", "--configfile", "b.yaml", "-n"],
    ["--configfiles=a.yaml", "-C", "x=1", "y=2", "--forcerun", "r"],
    ["-n", "all", "--config", "x=1", "figures={dpi: 50}", "-q"],
    ["--until", "report", "--directory", "d", "--workflow-profile", "none"],
])
def test_the_config_arguments_are_found_as_snakemake_finds_them(argv):
    from snakemake.cli import get_argument_parser

    from saltpipe.launcher.arguments import config_sources

    theirs = get_argument_parser().parse_args(argv)
    ours = config_sources(argv)
    assert list(ours.configfiles) == [str(p) for p in theirs.configfile]
    assert list(ours.config) == list(theirs.config or [])
    assert ours.directory == (None if theirs.directory is None else str(theirs.directory))
    assert ours.no_workflow_profile == (theirs.workflow_profile == "none")


def test_a_failed_run_with_a_stale_lock_says_how_to_clear_it(tmp_path, monkeypatch, capsys):
    """The locks present and the run failing with them still there: the hint; the run
    succeeding (the locks were another run's files): no hint."""
    locks = tmp_path / ".snakemake" / "locks"
    locks.mkdir(parents=True)
    (locks / "0.output.lock").write_text("results/report/index.html\n")
    monkeypatch.chdir(tmp_path)
    for status in (1, 0):
        monkeypatch.setattr(launcher_run, "snakemake_command",
                            lambda argv, s=status: [sys.executable, "-c", f"raise SystemExit({s})"])
        assert cli.main(["run", "--cores", "2"]) == status
        err = capsys.readouterr().err
        assert ("make reproduce ARGS=--unlock" in err) == (status == 1), err


def _saltpipe(args, cwd, **env):
    environment = {**os.environ, "PYTHONPATH": str(ROOT / "src"), **env}
    code = ("import sys; from saltpipe import cli; status = cli.main(sys.argv[1:]); "
            "assert 'snakemake' not in sys.modules, 'Snakemake imported'; sys.exit(status)")
    return subprocess.run([sys.executable, "-c", code, *args], cwd=cwd, capture_output=True,
                          text=True, env=environment, timeout=120)


def test_the_commands_as_programs_import_no_snakemake_for_a_bad_config(tmp_path):
    (tmp_path / "a.yaml").write_text(CI.replace("  mu: 0.5\n", "  mu: 0.5\n  mu: 0.3\n"))
    for command in (["run", "--cores", "2"], ["check"]):
        done = _saltpipe([*command, "--configfile", "a.yaml"], tmp_path)
        assert done.returncode == 1 and "Traceback" not in done.stderr, done.stderr
        assert "a.yaml:9:3: the key 'mu' appears twice" in done.stderr, done.stderr


def test_make_reproduce_meets_a_real_stale_lock(tmp_path):
    """Snakemake itself refuses the run (a lock on an output of its DAG, as a SIGKILL leaves
    it: relative paths in .snakemake/locks/N.output.lock); no job runs."""
    locks = tmp_path / ".snakemake" / "locks"
    locks.mkdir(parents=True)
    (locks / "0.output.lock").write_text("results/report/index.html\n")
    done = subprocess.run(
        [sys.executable, "-m", "saltpipe.cli", "run", "-s", str(ROOT / "Snakefile"), "--cores",
         "1", "--configfile", str(ROOT / "config" / "ci.yaml")], cwd=tmp_path,
        capture_output=True, text=True, timeout=300,
        env={**os.environ, "PYTHONPATH": str(ROOT / "src")})
    assert done.returncode == 1
    assert "Directory cannot be locked" in done.stderr + done.stdout
    assert "make reproduce ARGS=--unlock" in done.stderr
    assert not (tmp_path / "results").exists()
