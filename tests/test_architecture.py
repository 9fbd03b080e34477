"""The module boundaries of src/saltpipe, from every import statement (function-local
ones included): data flows one way, YAML -> parameters -> solver -> Dataset -> netCDF ->
figure, so

- there is no import cycle between saltpipe's modules;
- config (YAML -> parameter objects) imports no solver and no io;
- a solver (dem, pt, dc, rebound) imports no io, config, plotting, report or stages;
- plotting imports no solver, config, stages or report (it draws Datasets);
- targets (what the workflow's rules ask for, read as the Snakefile loads) imports no io,
  plotting, stages, report, verification or workflow, and no solver at import time (the
  threshold study's walk loads the bisection, dc.threshold, where it reads a state);
- plan (`saltpipe plan`, a cost estimate) runs no job: it imports no io, plotting, stages or
  verification, and of the solvers only the analytical PT (pt.analytic).

and pylint's duplicate-code check finds nothing in src/, and no module is over 600 lines.
"""
import ast
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"
PACKAGE = SRC / "saltpipe"
SOLVERS = ("saltpipe.dem", "saltpipe.pt", "saltpipe.dc", "saltpipe.rebound")


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(SRC).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _imports(path: Path, tree=None) -> set[str]:
    """saltpipe modules imported anywhere in the file (resolved, absolute), or in `tree`,
    a part of it."""
    name = _module_name(path)
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text()) if tree is None else tree):
        if isinstance(node, ast.Import):
            found |= {a.name for a in node.names if a.name.startswith("saltpipe")}
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if not target.startswith("saltpipe"):
                continue
            # `from pkg import module` imports the module; `from module import name` the module
            for alias in node.names:
                candidate = f"{target}.{alias.name}"
                found.add(candidate if _exists(candidate) else target)
    return found - {name}


def _module_level_imports(path: Path) -> set[str]:
    """saltpipe modules the file imports when it is imported (not inside a function)."""
    class TopLevel(ast.NodeTransformer):
        def visit_FunctionDef(self, node):
            return None

        visit_AsyncFunctionDef = visit_FunctionDef
        visit_Lambda = visit_FunctionDef

    tree = TopLevel().visit(ast.parse(path.read_text()))
    return _imports(path, tree)


def _exists(module: str) -> bool:
    path = SRC.joinpath(*module.split("."))
    return path.with_suffix(".py").exists() or (path / "__init__.py").exists()


@pytest.fixture(scope="module")
def graph() -> dict[str, set[str]]:
    return {_module_name(p): _imports(p) for p in PACKAGE.rglob("*.py")}


def _within(module: str, prefixes) -> bool:
    return any(module == p or module.startswith(p + ".") for p in prefixes)


def test_the_walk_sees_function_local_imports(graph):
    """(a check of the test itself: the DC stages import the DC driver inside a function)"""
    assert "saltpipe.dc.run" in graph["saltpipe.stages.dc"]


def test_no_import_cycle(graph):
    state, cycles = {}, []

    def visit(node, stack):
        state[node] = "open"
        for nxt in sorted(graph.get(node, ())):
            if nxt not in graph:
                continue
            # a package's __init__ that only re-exports its own submodules is not a cycle
            if node.startswith(nxt + ".") and nxt in graph and node in graph[nxt]:
                continue
            if state.get(nxt) == "open":
                cycles.append(stack[stack.index(nxt):] + [nxt] if nxt in stack else [node, nxt])
            elif nxt not in state:
                visit(nxt, stack + [nxt])
        state[node] = "done"

    for module in sorted(graph):
        if module not in state:
            visit(module, [module])
    assert not cycles, cycles


def test_config_imports_no_solver_and_no_io(graph):
    modules = [m for m in graph if _within(m, ("saltpipe.config",))]
    assert "saltpipe.config" in modules
    bad = {(m, i) for m in modules for i in graph[m] if _within(i, SOLVERS + ("saltpipe.io",))}
    assert not bad, sorted(bad)


@pytest.mark.parametrize("layer, forbidden", [
    (SOLVERS, ("saltpipe.io", "saltpipe.config", "saltpipe.plotting", "saltpipe.report",
               "saltpipe.stages", "saltpipe.verification")),
    (("saltpipe.plotting",), SOLVERS + ("saltpipe.config", "saltpipe.stages", "saltpipe.report")),
    (("saltpipe.targets",), ("saltpipe.io", "saltpipe.plotting", "saltpipe.stages",
                             "saltpipe.report", "saltpipe.verification", "saltpipe.workflow",
                             *(s for s in SOLVERS if s != "saltpipe.dc"), "saltpipe.dc.run",
                             "saltpipe.dc.kernel")),
    (("saltpipe.plan",), ("saltpipe.io", "saltpipe.plotting", "saltpipe.stages",
                          "saltpipe.verification", "saltpipe.dem", "saltpipe.dc",
                          "saltpipe.rebound", "saltpipe.pt.family", "saltpipe.pt.numeric",
                          "saltpipe.pt.member", "saltpipe.pt.collocation")),
])
def test_layers_import_only_downstream(graph, layer, forbidden):
    bad = {(m, i) for m, deps in graph.items() if _within(m, layer)
           for i in deps if _within(i, forbidden)}
    assert not bad, sorted(bad)


def test_targets_imports_no_solver_at_import_time():
    """The Snakefile imports saltpipe.targets: it loads no solver module (numba's kernels,
    numpy's solvers) to build a DAG; the threshold walk imports dc.threshold in a function."""
    found = {(p.name, m) for p in (PACKAGE / "targets").glob("*.py")
             for m in _module_level_imports(p) if _within(m, SOLVERS)}
    assert not found, sorted(found)
    assert any("saltpipe.dc.threshold" in _imports(p) for p in (PACKAGE / "targets").glob("*.py"))


def test_no_duplicated_code_in_src():
    """pylint's duplicate-code check (six or more similar lines) finds nothing in src/."""
    import subprocess
    import sys

    run = subprocess.run([sys.executable, "-m", "pylint", "--disable=all", "--enable=duplicate-code",
                          "--min-similarity-lines=6", str(PACKAGE)], capture_output=True, text=True,
                         timeout=300)
    assert "No module named pylint" not in run.stderr, "pip install -e '.[test]' installs pylint"
    assert run.returncode == 0, run.stdout


#: the house rule: modules by job, none longer than this
MAX_MODULE_LINES = 600


def _modules_over(limit: int) -> set[str]:
    """The modules of src/saltpipe with more than `limit` lines (as wc -l counts them)."""
    return {str(p.relative_to(PACKAGE)) for p in PACKAGE.rglob("*.py")
            if p.read_text().count("\n") > limit}


def test_no_module_is_over_600_lines():
    """No module under src/saltpipe has more than MAX_MODULE_LINES lines: no exception."""
    long = sorted(f"{name} ({(PACKAGE / name).read_text().count(chr(10))} lines)"
                  for name in _modules_over(MAX_MODULE_LINES))
    assert not long, f"over {MAX_MODULE_LINES} lines: {', '.join(long)}"


def test_the_line_count_counts_lines(tmp_path, monkeypatch):
    """(a check of the test itself) a module of 601 lines is over, one of 600 is not."""
    monkeypatch.setattr(sys.modules[__name__], "PACKAGE", tmp_path)
    (tmp_path / "a.py").write_text("x = 1\n" * 601)
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "b.py").write_text("x = 1\n" * 600)
    assert _modules_over(MAX_MODULE_LINES) == {"a.py"}
