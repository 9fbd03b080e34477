"""Pinned regression values of the headline numbers.

These are not physics checks (the other tests are): they catch an unintended change of a
result. Each value was produced by this build and is pinned with the tolerance its
computation deserves; a change that moves one on purpose regenerates them with

    python tests/test_regression.py

(which prints the current values in the form of PINNED) and says why in its commit.
All use the paper's rebound law, so that they do not move with the impact shots, except
the shot value itself.
"""
from dataclasses import replace

import numpy as np
import pytest

from saltpipe.dc.run import DCOptions, simulate
from saltpipe.dem.bed import make_bed
from saltpipe.dem.shots import restitution_statistics, run_shots
from saltpipe.params import PAPER_REBOUND_LAW, ContactLaw, Flow, ShotOptions
from saltpipe.pt import analytic, numeric

import cpu_pins

#: name -> (value, relative tolerance). Deterministic solvers: round-off-level tolerances;
#: the DC run is chaotic, so a change of round-off order in its kernel moves it by more.
PINNED = {
    # numerical PT, St = 100, Sh = 0.05, paper's law: the fold (largest M) and Q there
    "pt_fold_hold_up": (0.07236976731109654, 1e-7),
    "pt_fold_flux": (0.33523464805976116, 1e-7),
    # analytical Sh_c St^2 (the same for every St), paper's law
    "critical_shields_St2": (149.1584363205514, 1e-9),
    # e_vec of 500 shots at 30 deg, speed 20, seed stream (2022, 0), regular bed of 256
    "shots_e_vec_30": (0.8160152966587338, 1e-9),
    # a short DC run: M = 1.2e-2, 512 d, averaging 300, seed 2022 (per CPU: DC_FLUX)
    "dc_flux": (None, 1e-6),
}

#: the DC run is chaotic: a last bit rounded otherwise by another instruction set moves its
#: flux by its statistical error (4 % here), so its pin is per instruction-set family
#: (tests/cpu_pins.py): one made on an AVX-512 machine, one on an AVX2-only one; both
#: hold at main 43994e9
DC_FLUX = {
    frozenset({"avx2", "avx512f", "fma"}): 2.2342661067884335,
    frozenset({"avx2", "fma"}): 2.321278584166504,
}


def current() -> dict:
    """The values PINNED pins, computed afresh."""
    fam = numeric.numeric_family(Flow(100.0, 0.05), PAPER_REBOUND_LAW,
                                 replace(numeric.NumericOptions(), members=9))
    shields = analytic.critical_shields(100.0, PAPER_REBOUND_LAW)
    shots = run_shots(make_bed("regular", 256), ContactLaw(), ShotOptions(), 20.0, 30.0, 500,
                      np.random.default_rng([2022, 0]))
    opts = DCOptions(domain_length=512.0, grid_height=400.0, averaging_time=300.0,
                     transient_min=100.0, steady_window=100.0, max_time=1500.0)
    dc = simulate(100.0, 0.05, 1.2e-2, opts, make_bed("regular", 256), ContactLaw(), seed=2022)
    return {"pt_fold_hold_up": fam.scalars["fold_hold_up"],
            "pt_fold_flux": fam.scalars["fold_flux"],
            "critical_shields_St2": shields.critical_shields * 100.0**2,
            "shots_e_vec_30": restitution_statistics(shots.impact, shots.rebound,
                                                     shots.status)["e_vec"],
            "dc_flux": dc["scalars"]["flux"]}


@pytest.fixture(scope="module")
def values():
    return current()


@pytest.mark.parametrize("name", PINNED)
def test_pinned_value(values, name):
    value, rtol = PINNED[name]
    if name == "dc_flux":
        value = cpu_pins.pinned(DC_FLUX, "the DC run's flux")
    assert values[name] == pytest.approx(value, rel=rtol), (
        f"{name} moved: {values[name]!r} against the pinned {value!r}; if on purpose, "
        "regenerate (python tests/test_regression.py) and say why in the commit")


if __name__ == "__main__":
    print("CPU flags:", sorted(cpu_pins.cpu_flags()))
    for key, val in current().items():
        print(f"    {key!r}: ({float(val)!r}, {PINNED[key][1]:g}),")
