"""The config mistakes of issue 29 (class 1: errors raised before saltpipe sees the config;
class 3: a stale lock), each tried on one path, and counted: how many end with a clear
message (a non-zero exit, no traceback, and the file and line, or the key, named).

    python benchmarks/config_errors.py snakemake   # plain `snakemake --cores 2 ARGS`
    python benchmarks/config_errors.py run         # `saltpipe run --cores 2 ARGS` (make reproduce)
    python benchmarks/config_errors.py check       # `saltpipe check FILES --config ...`

Every case runs in a scratch directory with the repository's Snakefile (-s), as a dry run
(-n) except the stale-lock cases, where Snakemake refuses to start (no job runs). The
interpreter is this one: run it with the environment's python (PYTHONPATH=src for a
worktree).
"""
from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CI = (ROOT / "config" / "ci.yaml").read_text()
DC_LINE = CI.splitlines().index(next(l for l in CI.splitlines() if l.startswith("dc:"))) + 1
CI_LINES = CI.count("\n")
YTE = "__use_yte__: true\n" + CI.replace("  dpi: 100\n", "  dpi: ?EXPR\n")
DPI_LINE = 1 + CI.splitlines().index("  dpi: 100") + 1
DIR = object()        # a directory in place of a file

# class, name, {file: text or bytes or DIR}, snakemake arguments, regexes the output must hold
CASES = [
    ("syntax", "unclosed list", {"a.yaml": "contact:\n  k_n: 1.0e+7\n  mu: [0.5\nbed: {}\n"},
     ["--configfile", "a.yaml"], [r"a\.yaml:\d+:\d+"]),
    ("syntax", "tab indent", {"a.yaml": "contact:\n\tk_n: 1.0e+7\n"},
     ["--configfile", "a.yaml"], [r"a\.yaml:2:\d+"]),
    ("syntax", "mu:0.5", {"a.yaml": "contact:\n  k_n: 1.0e+7\n  mu:0.5\nbed:\n  seed: 1\n"},
     ["--configfile", "a.yaml"], [r"a\.yaml:\d+:\d+", "line 3"]),
    ("syntax", "two documents", {"a.yaml": "contact: {}\n---\nbed: {}\n"},
     ["--configfile", "a.yaml"], [r"a\.yaml:2:\d+"]),
    ("syntax", "undefined alias", {"a.yaml": "contact:\n  mu: *friction\n"},
     ["--configfile", "a.yaml"], [r"a\.yaml:2:\d+", "friction"]),
    ("syntax", "non-breaking space", {"a.yaml": "contact:\n  k_n: 1.0e+7\n\u00a0 mu: 0.5\n"},
     ["--configfile", "a.yaml"], [r"a\.yaml:3:1"]),
    ("syntax", "unclosed quote", {"a.yaml": 'contact:\n  friction_bound: "positive\nbed: {}\n'},
     ["--configfile", "a.yaml"], [r"a\.yaml:\d+:\d+", "line 2"]),
    ("syntax", "over-indented key", {"a.yaml": "contact:\n  k_n: 1.0e+7\n   mu: 0.5\n"},
     ["--configfile", "a.yaml"], [r"a\.yaml:3:\d+"]),
    ("empty", "empty file", {"a.yaml": ""}, ["--configfile", "a.yaml"], [r"a\.yaml", "empty"]),
    ("empty", "comments only", {"a.yaml": "# nothing yet\n"}, ["--configfile", "a.yaml"],
     [r"a\.yaml", "comments"]),
    ("empty", "top-level list", {"a.yaml": "- St: 100\n- St: 60\n"}, ["--configfile", "a.yaml"],
     [r"a\.yaml:1", "list"]),
    ("empty", "top-level scalar", {"a.yaml": "config.yaml\n"}, ["--configfile", "a.yaml"],
     [r"a\.yaml:1", "config.yaml"]),
    ("encoding/yte", "latin-1 comment", {"a.yaml": CI.replace("# saltpipe:", "# caf\xe9:", 1)
                                         .encode("latin-1")},
     ["--configfile", "a.yaml"], [r"a\.yaml:1:6", "0xe9"]),
    ("encoding/yte", "yte NameError", {"a.yaml": YTE.replace("EXPR", "base_dpi * 2")},
     ["--configfile", "a.yaml"], [rf"a\.yaml:{DPI_LINE}:", "NameError", "figures.dpi"]),
    ("encoding/yte", "yte SyntaxError", {"a.yaml": YTE.replace("EXPR", "100 +")},
     ["--configfile", "a.yaml"], [rf"a\.yaml:{DPI_LINE}:", "SyntaxError"]),
    ("encoding/yte", "yte ZeroDivisionError", {"a.yaml": YTE.replace("EXPR", "100 / 0")},
     ["--configfile", "a.yaml"], [rf"a\.yaml:{DPI_LINE}:", "ZeroDivisionError"]),
    ("--config", "figures.dpi=0", {}, ["--config", "figures.dpi=0"], ["figures.dpi", "figures="]),
    ("--config", "no =", {}, ["--config", "dpi"], ["--config dpi", "KEY=VALUE"]),
    ("--config", "1st=2", {}, ["--config", "1st=2"], ["1st"]),
    ("file system", "missing file", {}, ["--configfile", "missing.yaml"],
     [r"missing\.yaml", "no such file"]),
    ("file system", "a directory", {"conf": DIR}, ["--configfile", "conf"],
     [r"conf", "directory"]),
    ("file system", "second file missing", {"a.yaml": CI}, ["--configfile", "a.yaml", "b.yaml"],
     [r"b\.yaml", "no such file"]),
    ("duplicate keys", "two dc sections", {"a.yaml": CI + "dc:\n  seed: 12\n"},
     ["--configfile", "a.yaml"], [rf"line {DC_LINE}\b", rf"line {CI_LINES + 1}\b"]),
    ("duplicate keys", "nested key twice", {"a.yaml": CI.replace("  mu: 0.5\n", "  mu: 0.5\n  mu: 0.3\n")},
     ["--configfile", "a.yaml"], ["'mu'", "line 8 and line 9"]),
    ("duplicate keys", "flow mapping", {"a.yaml": CI.replace("{St: 60, Sh: 0.05, dc", "{St: 60, St: 80, Sh: 0.05, dc")},
     ["--configfile", "a.yaml"], ["'St'", rf"a\.yaml:{CI_LINES - 1}:", "columns"]),
    ("duplicate keys", "across two files", {"a.yaml": CI, "b.yaml": "figures:\n  dpi: 50\n  dpi: 60\n"},
     ["--configfile", "a.yaml", "b.yaml"], [r"b\.yaml:3:", "line 2 and line 3"]),
    ("stale lock", "default config", {".snakemake/locks/0.output.lock": "results/report/index.html\n"},
     [], ["ARGS=--unlock"]),
    ("stale lock", "reduced config", {".snakemake/locks/0.output.lock": "results/report/index.html\n"},
     ["--configfile", str(ROOT / "config" / "ci.yaml")], ["ARGS=--unlock"]),
]


def _command(path: str, args: list[str], lock: bool) -> list[str] | None:
    dry = [] if lock else ["-n"]
    snakemake = ["-s", str(ROOT / "Snakefile"), "--cores", "2", *dry, *args]
    if path == "snakemake":
        return [sys.executable, "-m", "snakemake", *snakemake]
    if path == "run":
        return [sys.executable, "-m", "saltpipe.cli", "run", *snakemake]
    if lock:
        return None            # (saltpipe check runs nothing: no lock to meet)
    files = [a for a in args if a != "--configfile"] if "--configfile" in args else []
    rest = args[args.index("--config"):] if "--config" in args else []
    return [sys.executable, "-m", "saltpipe.cli", "check", *files, *rest]


def _try(path, files, args, expect) -> tuple[bool, str] | None:
    with tempfile.TemporaryDirectory() as scratch:
        for name, text in files.items():
            target = Path(scratch, name)
            target.parent.mkdir(parents=True, exist_ok=True)
            if text is DIR:
                target.mkdir()
            else:
                target.write_bytes(text if isinstance(text, bytes) else text.encode())
        command = _command(path, args, ".snakemake/locks/0.output.lock" in files)
        if command is None:
            return None
        done = subprocess.run(command, cwd=scratch, capture_output=True, text=True, timeout=300,
                              errors="replace", env={**os.environ, "PYTHONPATH": str(ROOT / "src")})
        out = done.stdout + done.stderr
        shown = done.stderr if done.stderr.strip() else done.stdout
        clear = (done.returncode != 0 and "Traceback" not in out
                 and all(re.search(e, out) for e in expect))
        last = [l for l in shown.splitlines() if l.strip() and not l.startswith("saltpipe: nothing")][:1] or [""]
        return clear, f"rc={done.returncode} " + last[0][:110]


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("path", choices=("snakemake", "run", "check"))
    parser.add_argument("-v", "--verbose", action="store_true", help="each case's last line")
    args = parser.parse_args(argv)
    counts: dict[str, list[int]] = {}
    for group, name, files, snakemake_args, expect in CASES:
        result = _try(args.path, files, snakemake_args, expect)
        if result is None:
            continue
        clear, line = result
        tally = counts.setdefault(group, [0, 0])
        tally[0] += clear
        tally[1] += 1
        if args.verbose:
            print(f"{'ok  ' if clear else 'FAIL'} {group:15} {name:22} {line}")
    for group, (clear, tried) in counts.items():
        print(f"{group:15} {clear}/{tried} clear")
    total = [sum(c[i] for c in counts.values()) for i in (0, 1)]
    print(f"{'all':15} {total[0]}/{total[1]} clear ({args.path})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
