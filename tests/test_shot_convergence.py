"""Work-precision of the impact shots: the discretisation error falls as dt^2 (the claim of
bounce.py), the spread over seeds as N^-1/2, and the dataset carries what its figure needs.
Expected values are analytic (2, -1/2, exact power laws) or computed here independently."""
import math

import numpy as np
import pytest

from saltpipe import io, plotting
from saltpipe.dem.bed import make_bed
from saltpipe.dem.convergence import (
    QUANTITIES, discretisation_study, finer_half, power_law_exponent, spread_relative_error,
    statistical_study)
from saltpipe.dem.shots import run_shots
from saltpipe.params import ContactLaw, ShotOptions
from saltpipe.plotting.rebound import shot_work_precision

SPEED, SEED = 20.0, 5


@pytest.fixture(scope="module")
def bed():
    return make_bed("regular", 16)


def test_power_law_exponent_and_finer_half_on_exact_data():
    n = np.array([6, 12, 25, 50, 100, 200])
    assert power_law_exponent(n, 3.0 * n**-2.0) == pytest.approx(-2.0, abs=1e-12)
    assert power_law_exponent(n, np.r_[0.0, np.nan, 3.0 * n[2:] ** -0.5]) == pytest.approx(-0.5)
    assert math.isnan(power_law_exponent(n, np.r_[1.0, np.zeros(5)]))
    assert finer_half(n).tolist() == [False, False, False, True, True, True]
    assert finer_half([6, 12, 25, 50]).tolist() == [False, True, True, True]
    assert finer_half([12, 6]).tolist() == [True, True]
    # sample standard deviation of normal data: var(s)/sigma^2 -> 1/(2 (n - 1))
    assert spread_relative_error(9) == pytest.approx(0.25)


def test_discretisation_error_falls_as_dt_squared(bed):
    angles, steps, reference = [10.0, 90.0], [12, 25, 50, 100], 400
    study = discretisation_study(bed, ContactLaw(), ShotOptions(), SPEED, angles, 40, SEED,
                                 steps, reference, "e_vec")
    order = dict(zip(QUANTITIES, study["discretisation_order"]))
    for name in ("e", "e_vec", "e_y"):
        assert order[name] == pytest.approx(2.0, abs=0.4), order
    assert np.median(list(order.values())) == pytest.approx(2.0, abs=0.3), order
    # the errors fall by ~2^2 per doubling over the whole range too, not only its finer half
    whole = [-power_law_exponent(steps, e) for e in study["discretisation_error"][:3]]
    assert np.all(np.abs(np.array(whole) - 2.0) < 0.4), whole
    # the reference is the same shots as a campaign of that seed: e_vec computed here
    for i, angle in enumerate(angles):
        shots = run_shots(bed, ContactLaw(), ShotOptions(steps_per_contact=reference,
                                                          max_contact_steps=100_000 * 8),
                          SPEED, angle, 40, np.random.default_rng([SEED, i]))
        v_in = np.hypot(shots.impact[:, 0], shots.impact[:, 1]).mean()
        v_out = np.hypot(shots.rebound[:, 0].mean(), shots.rebound[:, 1].mean())
        assert study["e_vec_reference"][i] == pytest.approx(v_out / v_in, rel=1e-12)
    assert np.all(study["discretisation_wall_time"] > 0)


def test_statistical_spread_falls_as_one_over_root_n(bed):
    angles, counts, repeats = [20.0, 90.0], [25, 400], 12
    study = statistical_study(bed, ContactLaw(), ShotOptions(), SPEED, angles, counts, repeats,
                              SEED, "e_vec")
    spread = np.std(study["e_y_by_shots"], axis=1, ddof=1)          # (N, angle)
    ratio = spread[0] / spread[1]
    assert np.all((ratio > 4.0 / 2) & (ratio < 4.0 * 2)), ratio      # sqrt(400/25) = 4
    # against sigma/sqrt(N) with sigma the shot-to-shot scatter of an independent campaign;
    # a spread of 12 samples is itself uncertain by 1/sqrt(22) = 21 %: 0.6 is three of those
    for i, angle in enumerate(angles):
        shots = run_shots(bed, ContactLaw(), ShotOptions(), SPEED, angle, 4000,
                          np.random.default_rng(99))
        sigma = shots.rebound[:, 1].std(ddof=1) / abs(shots.impact[:, 1].mean())
        for k, n in enumerate(counts):
            assert spread[k, i] == pytest.approx(sigma / math.sqrt(n), rel=0.6), (angle, n)
    assert study["statistical_wall_time"][1] > study["statistical_wall_time"][0]


@pytest.fixture(scope="module")
def dataset(shot_convergence_file):
    return io.open_dataset(shot_convergence_file)


def test_dataset_is_annotated_and_marks_the_defaults(dataset):
    for name in dataset.variables:
        assert dataset[name].attrs["units"] and dataset[name].attrs["long_name"], name
    assert dataset.attrs["default_steps_per_contact"] == 25
    assert dataset.attrs["default_shots_per_angle"] == 50
    assert dataset.attrs["reference_steps_per_contact"] == 200 and dataset.attrs["fit_to"] == "e_vec"
    assert {"git_commit", "config", "config_sha256"} <= set(dataset.attrs)
    assert list(dataset["quantity"].values) == list(QUANTITIES)
    assert dataset.sizes == {"steps_per_contact": 3, "nominal_angle": 2, "shots_per_angle": 2,
                             "repeat": 3, "quantity": len(QUANTITIES)}
    # the largest error over the angles of e_vec, recomputed from the stored values
    error = np.abs(dataset["e_vec_by_steps"] - dataset["e_vec_reference"]).max("nominal_angle")
    np.testing.assert_allclose(dataset["discretisation_error"].sel(quantity="e_vec"), error)


def test_work_precision_figure_renders(dataset, tmp_path):
    fig = shot_work_precision(dataset)
    axes = fig.get_axes()
    assert len(axes) == 2 and all(ax.has_data() for ax in axes)
    assert all(ax.get_xscale() == ax.get_yscale() == "log" for ax in axes)
    plotting.save(fig, [tmp_path / "w.pdf", tmp_path / "w.png"], dpi=50)
    assert (tmp_path / "w.png").stat().st_size > 1000
