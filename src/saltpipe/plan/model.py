"""The cost model: a job's seconds from its size, and its calibration from benchmark files.

A job of a group with sizes (saltpipe.plan.sizes: DC runs, the numerical PT, impact shots)
costs start + sum_k c_k x_k, x_k its sizes in millions of their units, start the job's
fixed start-up (the interpreter, the imports, numba loading its cache; a DC run's job hands
its run to a warm worker and pays little of it). Every other rule costs its constant
start. A rule without a benchmark file (report, all) has a constant of its own, and a run
pays `run_start` once (Snakemake reading the Snakefile and building its DAG).

The stored defaults (src/saltpipe/data/cost_model.yaml) were fitted by calibrate() from one
reference run; calibrate() on the benchmark files of the last run refits each group that
has jobs there (the others keep the stored values).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

#: the stored defaults, shipped with the package
DEFAULTS = Path(__file__).resolve().parents[1] / "data" / "cost_model.yaml"


@dataclass
class Group:
    """The cost of one group's jobs: start + sum(per_million[k] * size[k])."""
    start: float
    per_million: tuple[float, ...] = ()

    def seconds(self, size) -> float:
        if len(size) != len(self.per_million):
            raise ValueError(f"a size of {len(size)} numbers for a group of "
                             f"{len(self.per_million)} coefficients")
        return self.start + sum(c * x for c, x in zip(self.per_million, size))


@dataclass
class CostModel:
    """Every group's cost, the fallbacks and where the numbers came from."""
    groups: dict[str, Group]
    default_start: float            # a rule no calibration has seen
    no_benchmark: dict[str, float]  # rules that write no benchmark file
    run_start: float
    source: str
    calibrated: dict[str, int] = field(default_factory=dict)   # group -> jobs fitted on

    def seconds(self, group: str, size=()) -> float:
        """A job's estimated seconds (group: sizes.group_of(rule))."""
        if group in self.no_benchmark:
            return self.no_benchmark[group]
        if group in self.groups:
            return self.groups[group].seconds(size)
        if size:
            raise ValueError(f"group {group!r} has sizes but no coefficients in the cost "
                             f"model ({self.source})")
        return self.default_start

    def to_dict(self) -> dict:
        """The YAML form (from_dict reads it back), each number to 4 significant figures."""
        def r(x):
            return float(f"{x:.4g}")

        return {"source": self.source, "run_start": r(self.run_start),
                "default_start": r(self.default_start),
                "no_benchmark": {k: r(v) for k, v in self.no_benchmark.items()},
                "groups": {g: ({"start": r(v.start), "per_million": [r(c) for c in v.per_million]}
                               if v.per_million else {"start": r(v.start)})
                           for g, v in sorted(self.groups.items())}}


def from_dict(data: dict, where: str = "the cost model") -> CostModel:
    """A CostModel from its YAML form (to_dict); KeyError naming the missing key."""
    for key in ("source", "run_start", "default_start", "no_benchmark", "groups"):
        if key not in data:
            raise KeyError(f"{where}: no key {key!r} (keys: source, run_start, "
                           "default_start, no_benchmark, groups)")
    groups = {g: Group(float(v["start"]), tuple(float(c) for c in v.get("per_million", ())))
              for g, v in data["groups"].items()}
    return CostModel(groups, float(data["default_start"]),
                     {k: float(v) for k, v in data["no_benchmark"].items()},
                     float(data["run_start"]), str(data["source"]))


def load(path=DEFAULTS) -> CostModel:
    """The cost model stored in a YAML file (default: the package's)."""
    import yaml

    return from_dict(yaml.safe_load(Path(path).read_text()), str(path))


def fit_group(sizes, seconds, prior: Group | None = None) -> Group:
    """A group's cost fitted to its jobs' sizes and measured seconds.

    With sizes and enough jobs (at least two more than coefficients) whose sizes differ:
    non-negative least squares of start and the coefficients. With too few jobs and a
    prior: the prior's coefficients scaled by one factor, sum(measured) / sum(prior's).
    Without sizes: the mean.
    """
    import numpy as np
    from scipy.optimize import nnls

    seconds = np.asarray(seconds, dtype=float)
    if seconds.size == 0:
        raise ValueError("no job to fit a group on")
    width = len(sizes[0])
    if width == 0:
        return Group(float(seconds.mean()))
    x = np.asarray(sizes, dtype=float).reshape(len(seconds), width)
    varied = np.all(np.ptp(x, axis=0) > 0)
    if len(seconds) >= width + 2 and varied:
        coef, _ = nnls(np.column_stack([np.ones(len(seconds)), x]), seconds)
        return Group(float(coef[0]), tuple(float(c) for c in coef[1:]))
    if prior is None:
        return Group(float(seconds.mean()), (0.0,) * width)
    predicted = sum(prior.seconds(row) for row in x)
    scale = float(seconds.sum() / predicted) if predicted > 0 else 1.0
    return Group(prior.start * scale, tuple(c * scale for c in prior.per_million))


def calibrate(model: CostModel, measured, source: str) -> CostModel:
    """The model refitted on measured jobs: [(group, size, seconds)], each group that has
    jobs there fitted by fit_group (the stored group as its prior), the others kept.
    The fallback start becomes the median of the fitted constant groups."""
    import numpy as np

    by_group: dict[str, list] = {}
    for group, size, seconds in measured:
        by_group.setdefault(group, []).append((tuple(size), float(seconds)))
    groups = dict(model.groups)
    for group, rows in by_group.items():
        groups[group] = fit_group([r[0] for r in rows], [r[1] for r in rows],
                                  model.groups.get(group))
    constants = [g.start for name, g in groups.items() if not g.per_million and name in by_group]
    default = float(np.median(constants)) if constants else model.default_start
    return CostModel(groups, default, dict(model.no_benchmark), model.run_start, source,
                     {g: len(rows) for g, rows in by_group.items()})
