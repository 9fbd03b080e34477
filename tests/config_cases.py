"""The configs of issue 29 (class 2) that passed the dry run and failed, or lied, when run:
each an edit of config/ci.yaml, the key its refusal must name, by class. tests/test_config_checks.py
validates each; run as a script it counts, per class, the cases refused (or, for the
integer class, coerced to int) by the saltpipe on the path:

    PYTHONPATH=src python tests/config_cases.py            # this tree
    PYTHONPATH=/tmp/base29/src python tests/config_cases.py  # another saltpipe, the same cases

(each case edits the config/ci.yaml of the saltpipe tree on the path).
"""
from __future__ import annotations

import copy
import functools
import re
from pathlib import Path


def _base_path() -> Path:
    """config/ci.yaml of the saltpipe tree on the path (src/saltpipe -> its root)."""
    import saltpipe
    return Path(saltpipe.__file__).resolve().parents[2] / "config" / "ci.yaml"


def _hold_up_fit():
    return [
        ("case hold-up 0.5", {"cases[1].dc.hold_ups": [0.5]}, "cases[1].dc.hold_ups"),
        ("case hold-up 0.9", {"cases[1].dc.hold_ups": [1e-3, 0.9]}, "cases[1].dc.hold_ups"),
        ("dc.domain_length 0.5", {"dc.domain_length": 0.5}, "dc.domain_length"),
        ("case domain_length 40", {"cases[0].dc.domain_length": 40}, "cases[0].dc.hold_ups"),
        ("study hold-up 5", {"dc_convergence.hold_up": 5}, "dc_convergence.hold_up"),
        ("study hold-up 0.8", {"dc_convergence.hold_up": 0.8}, "dc_convergence.hold_up"),
        ("study knob domain_length", {"dc_convergence.hold_up": 0.3,
                                      "dc_convergence.knobs.domain_length": [128, 256]},
         "dc_convergence"),
        ("extremes hold-up 5", {"dc_extremes.runs[0].hold_up": 5}, "dc_extremes.runs[0].hold_up"),
        ("extremes hold-up 0.5", {"dc_extremes.runs[1].hold_up": 0.5},
         "dc_extremes.runs[1].hold_up"),
        ("threshold bracket to 5", {"studies.threshold.bracket": [0.031, 5]},
         "studies.threshold.bracket"),
        ("threshold bracket to 0.6", {"studies.threshold.bracket": [0.031, 0.6]},
         "studies.threshold.bracket"),
    ]


def _memory():
    return [
        ("dc.bin_height 1e-9", {"dc.bin_height": 1e-9}, "dc.bin_height"),
        ("dc.bin_height 1e-6", {"dc.bin_height": 1e-6}, "dc.bin_height"),
        ("case grid 1e5 of bins 1e-4", {"cases[1].dc.grid_height": 1e5, "dc.bin_height": 1e-4},
         "dc.bin_height"),
        ("collisions grid 1e5 of bins 1e-3", {"studies.collisions.grid_height": 1e5,
                                              "dc.bin_height": 1e-3},
         "studies.collisions.grid_height"),
        ("fluid_interval 1e-7", {"dc.fluid_interval": 1e-7, "dc.flight_step": 0.5},
         "dc.fluid_interval"),
        ("max_memory_gb 0.001", {"resources.max_memory_gb": 0.001}, "resources.max_memory_gb"),
    ]


#: (label, edits, key, the value validate must give the key: an int for an integral float)
def _integers():
    return [
        ("critical_shields.count 12.0", {"critical_shields.count": 12.0}, "critical_shields.count"),
        ("curves_samples 60.0", {"critical_shields.curves_samples": 60.0},
         "critical_shields.curves_samples"),
        ("pt_numeric.members 15.0", {"pt_numeric.members": 15.0}, "pt_numeric.members"),
        ("case pt_analytic.members 41.0", {"cases[0].pt_analytic": {"members": 41.0}},
         "cases[0].pt_analytic.members"),
        ("dc.steps_per_contact 50.0", {"dc.steps_per_contact": 50.0}, "dc.steps_per_contact"),
        ("knobs.seeds [1.0, 2.0]", {"dc_convergence.knobs.seeds": [1.0, 2.0]},
         "dc_convergence.knobs.seeds[0]"),
        ("shots_per_angle '200.0'", {"impact_shots.shots_per_angle": "200.0"},
         "impact_shots.shots_per_angle"),
        ("count 12.5 (not integral)", {"critical_shields.count": 12.5}, "critical_shields.count"),
        ("members 15.000001", {"pt_numeric.members": 15.000001}, "pt_numeric.members"),
    ]


def _below_one_particle():
    return [
        ("case hold-up 1e-7", {"cases[1].dc.hold_ups": [1e-7]}, "cases[1].dc.hold_ups"),
        ("case hold-up 1e-3 in L = 4", {"cases[1].dc.domain_length": 4.0}, "cases[1].dc.hold_ups"),
        ("study hold-up 1e-6", {"dc_convergence.hold_up": 1e-6}, "dc_convergence.hold_up"),
        ("study knob domain_length 16", {"dc_convergence.knobs.domain_length": [16, 256],
                                         "dc_convergence.hold_up": 1e-2}, "dc_convergence"),
        ("extremes hold-up 1e-6", {"dc_extremes.runs[0].hold_up": 1e-6},
         "dc_extremes.runs[0].hold_up"),
        ("threshold bracket from 1e-6", {"studies.threshold.bracket": [1e-6, 0.05]},
         "studies.threshold.bracket"),
    ]


def _grid_too_low():
    return [
        ("dc.grid_height 0.1", {"dc.grid_height": 0.1}, "dc.grid_height"),
        ("dc.grid_height 1, bins 2", {"dc.grid_height": 1, "dc.bin_height": 2}, "dc.grid_height"),
        ("case grid_height 0.3", {"cases[0].dc.grid_height": 0.3}, "cases[0].dc"),
        ("collisions grid_height 0.2", {"studies.collisions.grid_height": 0.2},
         "studies.collisions.grid_height"),
    ]


def _bounds():
    return [
        ("extremes k_n 1e13", {"dc_extremes.runs[1].k_n": 1e13}, "dc_extremes.runs[1].k_n"),
        ("extremes St 1e7", {"dc_extremes.runs[0].St": 1e7}, "dc_extremes.runs[0].St"),
        ("extremes Sh 1e5", {"dc_extremes.runs[0].Sh": 1e5}, "dc_extremes.runs[0].Sh"),
        ("pt_extremes.St 1e7", {"pt_extremes.St": [100, 1e7]}, "pt_extremes.St[1]"),
        ("robustness speed 5000", {"impact_shots_robustness.speeds": [1, 5000]},
         "impact_shots_robustness.speeds[1]"),
        ("robustness stiffness 1e13", {"impact_shots_robustness.stiffness": [1e5, 1e13]},
         "impact_shots_robustness.stiffness[1]"),
        ("initial_nodes > max_nodes", {"pt_numeric.initial_nodes": 300,
                                       "pt_numeric.max_nodes": 200}, "pt_numeric.initial_nodes"),
        ("pt_convergence.initial_nodes > max_nodes", {"pt_convergence.initial_nodes": [41, 6000]},
         "pt_convergence.initial_nodes"),
        ("knobs.seeds repeated", {"dc_convergence.knobs.seeds": [1, 2, 2]},
         "dc_convergence.knobs.seeds"),
        ("initial_spacing 0.5", {"dc.initial_spacing": 0.5}, "dc.initial_spacing"),
        ("initial_spacing 1.05 at p = 0.1", {"dc.initial_spacing": 1.05}, "dc.initial_spacing"),
    ]


def _duplicates():
    return [
        ("impact_shots.angles", {"impact_shots.angles": [2, 5, 10, 10, 90]},
         "impact_shots.angles[3]"),
        ("profile_hold_ups", {"pt_numeric.profile_hold_ups": [1.9e-4, 1.2e-2, 1.9e-4]},
         "pt_numeric.profile_hold_ups[2]"),
        ("case profile_hold_ups", {"cases[0].pt_numeric": {"profile_hold_ups": [1e-3, 1e-3]}},
         "cases[0].pt_numeric.profile_hold_ups[1]"),
        ("curves_St", {"critical_shields.curves_St": [20, 60, 20.0]},
         "critical_shields.curves_St[2]"),
        ("knobs.domain_length", {"dc_convergence.knobs.domain_length": [128, 256, 256]},
         "dc_convergence.knobs.domain_length[2]"),
        ("fig14_cases", {"figures.fig14_cases": [{"St": 100, "Sh": 0.05}, {"St": 60, "Sh": 0.05},
                                                 {"St": 100, "Sh": 0.05}]},
         "figures.fig14_cases[2]"),
        ("spin_shots.angles", {"spin_shots.angles": [2, 3, 3]}, "spin_shots.angles[2]"),
        ("sensitivity speeds", {"impact_shots_sensitivity.speeds": [5, 50, 5]},
         "impact_shots_sensitivity.speeds[2]"),
        ("knobs.steps_per_contact", {"dc_convergence.knobs.steps_per_contact": [25, 25]},
         "dc_convergence.knobs.steps_per_contact[1]"),
    ]


def _names():
    return [
        ("St 100.0001, 100.0004", {"cases[1].St": 100.0001, "cases[2].St": 100.0004,
                                   "cases[2].Sh": 0.05, "figures.fig14_cases": [
                                       {"St": 100, "Sh": 0.05}]}, "100.0004"),
        ("Sh 0.05000001, 0.05000004", {"cases[1].Sh": 0.05000001, "cases[2].St": 60,
                                      "cases[2].Sh": 0.05000004}, "0.05000004"),
        ("St 60, 60.00001", {"cases[2].St": 60.00001, "cases[2].Sh": 0.05}, "60.00001"),
    ]


INTEGERS = "float for a count"
#: class -> its cases (label, edits of config/ci.yaml, the key its message names)
CLASSES = {"hold-up does not fit": _hold_up_fit(), "grid memory": _memory(),
           INTEGERS: _integers(), "hold-up below one particle": _below_one_particle(),
           "grid too low": _grid_too_low(), "bounds in one place only": _bounds(),
           "duplicates in lists": _duplicates(), "colliding names": _names()}


def _steps(path: str):
    return [int(p) if p.isdigit() else p for p in re.findall(r"[^.\[\]]+", path)]


def edited(base: dict, edits: dict) -> dict:
    """A deep copy of base with each dotted key path (cases[0].dc.hold_ups) set."""
    config = copy.deepcopy(base)
    for path, value in edits.items():
        *parents, last = _steps(path)
        node = config
        for step in parents:
            node = node.setdefault(step, {}) if isinstance(step, str) else node[step]
        node[last] = value
    return config


@functools.lru_cache(maxsize=1)
def _base() -> dict:
    from saltpipe.config import read_yaml
    return read_yaml(_base_path())


def base_config() -> dict:
    """A fresh copy of config/ci.yaml's document."""
    return copy.deepcopy(_base())


def lookup(config: dict, path: str):
    node = config
    for step in _steps(path):
        node = node[step]
    return node


def outcome(case, coerced: bool = False) -> tuple[bool, str]:
    """(handled, message): refused with a message naming the key or, with `coerced` (the
    integer class), validated into an int."""
    from saltpipe.config import ConfigError, validate
    _, edits, key = case
    try:
        config = validate(edited(base_config(), edits))
    except ConfigError as err:
        return key in str(err), str(err)
    except Exception as err:   # noqa: BLE001  (a crash is not a clear message)
        return False, f"{type(err).__name__}: {err}"
    value = lookup(config, key) if coerced else None
    if not coerced or isinstance(value, bool) or not isinstance(value, int):
        return False, f"accepted ({key} = {value!r})"
    return True, f"accepted, {key} = {value!r}"


def main() -> int:
    total = 0
    for name, cases in CLASSES.items():
        results = [outcome(c, name == INTEGERS) for c in cases]
        handled = sum(ok for ok, _ in results)
        total += handled
        print(f"{name}: {handled} of {len(cases)}")
        for (label, *_), (ok, message) in zip(cases, results):
            print(f"    {'ok  ' if ok else 'MISS'} {label}: {message.splitlines()[-1][:150]}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
