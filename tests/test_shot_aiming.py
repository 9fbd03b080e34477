"""Impact shots under a uniform incoming flux (dem/shots.initial_states).

The reference for "uniform flux" is geometric: a particle arriving on a straight line of
angle theta crosses any horizontal level above the bed's reach at a uniformly distributed
abscissa. The intercepts recomputed from each shot's recorded first touch and impact
velocity must therefore be uniform over the bed period (Kolmogorov-Smirnov); the previous
aiming (a point drawn uniformly along the contact envelope of the bed, launched from just
above the reach) is rebuilt here to show that the test rejects it.
"""
import math

import numpy as np
import pytest
from scipy import stats

from saltpipe.dem.bed import make_bed, surface_height
from saltpipe.dem.bounce import STATUS_OK, line_touch, shoot_many
from saltpipe.dem.shots import (SHOT_RADIUS, initial_states, intercept_level,
                                restitution_statistics, run_shots, time_step)
from saltpipe.params import ContactLaw, ShotOptions

BED = make_bed("regular", 64)
SPEED = 20.0


def _intercept_phase(impact_x, impact_y, vx, vy, level):
    """Where the straight line through the first touch, along the impact velocity,
    crosses the level, as a phase in [0, 1) of the regular bed's unit spacing (the bed,
    and so any aiming bias, repeats with that spacing)."""
    return (impact_x - vx * (level - impact_y) / (-vy)) % 1.0


def _envelope_aiming(bed, speed, angle_deg, count, rng, clearance=0.01):
    """The aiming this module replaced: an aim point uniform along the bed's contact
    envelope, reached from a start at `clearance` above the reach with the nominal velocity."""
    theta = math.radians(angle_deg)
    target_x = rng.uniform(0.0, bed.period, count)
    target_y = surface_height(bed, target_x, SHOT_RADIUS)
    start_y = bed.top + SHOT_RADIUS + clearance
    vx, vy = speed * math.cos(theta), -speed * math.sin(theta)
    if angle_deg == 90.0:
        vx = 0.0
    flight = -vy - np.sqrt(vy * vy - 2.0 * (start_y - target_y))
    return target_x - vx * flight, np.full(count, start_y), np.full(count, vx), vy + flight


def _shoot(bed, x0, y0, vx0, vy0, law=ContactLaw(), options=ShotOptions()):
    return shoot_many(x0, y0, vx0, vy0, np.zeros_like(x0), SHOT_RADIUS, bed.x, bed.y,
                      bed.radius, bed.period, law.kernel_array(), time_step(law, options),
                      options.max_contact_steps)


def test_line_touch_is_the_first_entry_along_the_line():
    """Against a dense scan of the line: the first sample within reach of a bed sphere."""
    rng = np.random.default_rng(5)
    bed = make_bed("random", 32, 0.1, seed=3)
    level = intercept_level(bed, 0.01)
    reach_all = bed.radius + SHOT_RADIUS
    centres = np.concatenate([bed.x - bed.period, bed.x, bed.x + bed.period, bed.x + 2 * bed.period])
    heights, reaches = np.tile(bed.y, 4), np.tile(reach_all, 4)
    for angle in (3.0, 20.0, 60.0):
        dx, dy = math.cos(math.radians(angle)), -math.sin(math.radians(angle))
        for x0 in rng.uniform(0, bed.period, 5):
            s, u = line_touch(x0, level, dx, dy, SHOT_RADIUS, bed.x, bed.y, bed.radius, bed.period)
            grid = np.linspace(0.0, s + 0.05, 20001)
            px, py = x0 + grid * dx, level + grid * dy
            inside = ((px[:, None] - centres) ** 2 + (py[:, None] - heights) ** 2
                      < reaches ** 2).any(axis=1)
            first = grid[np.argmax(inside)]
            assert u >= 0 and abs(first - s) <= grid[1] + 1e-12


@pytest.mark.parametrize("angle", [2.0, 10.0, 45.0, 90.0])
def test_every_first_touch_is_the_planned_touch_at_the_nominal_velocity(angle):
    starts = initial_states(BED, SPEED, angle, 400, np.random.default_rng([4, 1]))
    shots = run_shots(BED, ContactLaw(), ShotOptions(), SPEED, angle, 400,
                      np.random.default_rng([4, 1]))
    assert np.all(shots.status == STATUS_OK)
    np.testing.assert_allclose(shots.impact_position[:, 0], starts.touch_x, rtol=0, atol=1e-9)
    np.testing.assert_allclose(shots.impact_position[:, 1], starts.touch_y, rtol=0, atol=1e-9)
    theta = math.radians(angle)
    nominal = SPEED * np.array([0.0 if angle == 90 else math.cos(theta), -math.sin(theta)])
    np.testing.assert_allclose(shots.impact, np.broadcast_to(nominal, shots.impact.shape),
                               rtol=0, atol=1e-9 * SPEED)
    measured = np.degrees(np.arctan2(-shots.impact[:, 1], shots.impact[:, 0]))
    np.testing.assert_allclose(measured, angle, rtol=0, atol=1e-8)


@pytest.mark.parametrize("angle", [2.0, 5.0])
def test_intercepts_are_uniform_and_the_envelope_aiming_is_not(angle):
    count, level = 4000, intercept_level(BED, 0.01)
    shots = run_shots(BED, ContactLaw(), ShotOptions(), SPEED, angle, count,
                      np.random.default_rng([9, 2]))
    phase = _intercept_phase(shots.impact_position[:, 0], shots.impact_position[:, 1],
                             shots.impact[:, 0], shots.impact[:, 1], level)
    assert stats.kstest(phase, "uniform").pvalue > 1e-3
    old = _envelope_aiming(BED, SPEED, angle, count, np.random.default_rng([9, 2]))
    status, impact, _, _, _, impact_pos, _ = _shoot(BED, *old)
    ok = status == STATUS_OK
    old_phase = _intercept_phase(impact_pos[ok, 0], impact_pos[ok, 1], impact[ok, 0],
                                 impact[ok, 1], level)
    assert stats.kstest(old_phase, "uniform").pvalue < 1e-6


def test_normal_shots_keep_their_aim_points_and_restitution():
    """At 90 deg the line is vertical: the touch points are the first uniform draw (the
    former aim points), and e, e_vec, e_y agree with the former aiming within errors."""
    count = 1000
    rng = np.random.default_rng([2022, 0])
    starts = initial_states(BED, SPEED, 90.0, count, np.random.default_rng([2022, 0]))
    np.testing.assert_array_equal(starts.touch_x, rng.uniform(0.0, BED.period, count))
    new = run_shots(BED, ContactLaw(), ShotOptions(), SPEED, 90.0, count,
                    np.random.default_rng([2022, 0]))
    status, impact, rebound, _, _, _, _ = _shoot(
        BED, *_envelope_aiming(BED, SPEED, 90.0, count, np.random.default_rng([2022, 0])))
    a = restitution_statistics(new.impact, new.rebound, new.status)
    b = restitution_statistics(impact, rebound, status)
    for key in ("e", "e_vec", "e_y"):
        assert abs(a[key] - b[key]) <= 2 * math.hypot(a[key + "_err"], b[key + "_err"]) + 1e-12


def test_incoming_spin_is_omega_r_over_vx():
    starts = initial_states(BED, SPEED, 10.0, 5, np.random.default_rng(0), incoming_spin=-1.0)
    np.testing.assert_allclose(starts.w * SHOT_RADIUS, -starts.vx)
    none = initial_states(BED, SPEED, 10.0, 5, np.random.default_rng(0))
    assert np.all(none.w == 0.0)


def test_incoming_rolling_makes_grazing_rebounds_nearly_elastic():
    """A sphere arriving rolling (omega r = -v_x) has almost no slip at its contact point,
    so friction barely acts: e at 3 deg is close to 1, against about 0.89 from rest (the
    value of the no-spin campaign measured in the same test)."""
    rest = run_shots(BED, ContactLaw(), ShotOptions(), SPEED, 3.0, 300, np.random.default_rng(8))
    rolling = run_shots(BED, ContactLaw(), ShotOptions(), SPEED, 3.0, 300,
                        np.random.default_rng(8), incoming_spin=-1.0)
    e_rest = restitution_statistics(rest.impact, rest.rebound, rest.status)["e"]
    e_roll = restitution_statistics(rolling.impact, rolling.rebound, rolling.status)["e"]
    assert e_rest < 0.92 and e_roll > 0.97 and e_roll > e_rest + 0.05


def test_head_on_shot_gives_the_closed_form_restitution_against_an_immobile_sphere():
    from saltpipe.dem.contact import normal_restitution
    from saltpipe.dem.shots import head_on_restitution

    law = ContactLaw()
    closed = normal_restitution(law.k_n, law.gamma_n, 1.0)
    assert abs(closed - 0.914) < 5e-4   # the errata's value for Table 1's gamma_n
    # (gravity acts during the contact: an error of order t_c / v, plus dt^2)
    assert abs(head_on_restitution(BED, law, ShotOptions(), SPEED, 3) - closed) < 1e-3


def test_normal_impacts_split_by_the_spheres_they_touch():
    from saltpipe.dem.shots import normal_impact_split

    shots = run_shots(BED, ContactLaw(), ShotOptions(), SPEED, 90.0, 400, np.random.default_rng(3))
    split = normal_impact_split(shots)
    ok = shots.status == STATUS_OK
    assert split["fraction"].sum() == pytest.approx(1.0)
    assert split["fraction"][0] == pytest.approx(np.mean(shots.contacts[ok] == 1))
    one = ok & (shots.contacts == 1)
    speed_in = np.hypot(*shots.impact[one].T)
    assert split["e"][0] == pytest.approx(np.mean(np.hypot(*shots.rebound[one, :2].T) / speed_in))


def test_arrival_spin_ratio_is_the_median_over_small_angles():
    from saltpipe.dc.run import arrival_spin_ratio

    vx = np.array([100.0, 100.0, 100.0, 100.0, 10.0])
    vy = -vx * np.tan(np.radians([1.0, 2.0, 4.0, 30.0, 3.0]))
    diameter = np.array([1.0, 1.0, 1.1, 1.0, 0.9])
    spin = np.array([-200.0, -180.0, -150.0, 0.0, -40.0])
    ratio, n = arrival_spin_ratio(vx, vy, spin, diameter, 5.0)
    expected = np.median([-200 * 0.5 / 100, -180 * 0.5 / 100, -150 * 0.55 / 100, -40 * 0.45 / 10])
    assert n == 4 and ratio == pytest.approx(expected)
    assert arrival_spin_ratio(vx[3:4], vy[3:4], spin[3:4], diameter[3:4], 5.0)[1] == 0


def test_binned_restitution_errors_follow_the_scatter_of_both_velocities():
    """Binned DC-like impacts: e_vec and e_y per bin are ratios of means, and their standard
    errors (delta method with the impact velocities' scatter) match the spread of the same
    statistics over many independent samples, computed here directly."""
    from saltpipe.dem.shots import binned_restitution

    rng = np.random.default_rng(11)

    def sample(n):
        theta = np.radians(rng.uniform(2.0, 4.0, n))
        speed = rng.normal(100.0, 10.0, n)
        impact = np.stack([speed * np.cos(theta), -speed * np.sin(theta)], -1)
        rebound = np.stack([0.9 * impact[:, 0] + rng.normal(0, 3, n),
                            -3.0 * impact[:, 1] + rng.normal(0, 2, n)], -1)
        return impact, rebound

    edges = np.array([1.0, 5.0])
    stats_ = [binned_restitution(*sample(400), edges=edges) for _ in range(300)]
    one = stats_[0]
    for key in ("e_vec", "e_y"):
        spread = np.std([s[key][0] for s in stats_], ddof=1)
        assert one[key + "_err"][0] == pytest.approx(spread, rel=0.2)
    assert one["count"][0] == 400
