"""DC parts of the figures: the functions draw from small synthetic datasets with the
variable names of the PT and DC files, with and without the DC arguments. Only structure is
tested here (panels, data, DC artists), not values."""
import matplotlib.pyplot as plt
import numpy as np
import pytest
import xarray as xr

from saltpipe import plotting
from saltpipe.plotting import dc as dc_figs
from saltpipe.plotting import pt
from saltpipe.dem.shots import binned_restitution
from saltpipe.plotting.rebound import fig02

PT_NAMES = ("flux", "impact_angle", "impact_speed", "rebound_speed", "rebound_angle",
            "jump_height", "jump_length", "concentration_bed", "particle_stress_bed")
PROFILES = ("fluid_velocity", "particle_vx", "concentration", "particle_stress")
CASE_NAMES = ("flux", "impact_angle", "impact_speed", "jump_height", "jump_length",
              "concentration_bed", "particle_stress_bed")


def fake_numeric(St=100.0, Sh=0.05, n=30):
    """A PT family shaped like the paper's: M rises from 0 to a fold and falls back; the
    high-w half (M rising from the high-w end) is stable."""
    w = np.linspace(5.0, 60.0, n)
    s = (w - w[0]) / (w[-1] - w[0])
    hold_up = 0.05 * np.sin(np.pi * s) + 1e-6
    values = {name: ("rebound_vy", (1.0 + k) * (1.0 + w)) for k, name in enumerate(PT_NAMES)}
    values["hold_up"] = ("rebound_vy", hold_up)
    values["stable"] = ("rebound_vy", (s > 0.5).astype(np.int8))
    profile_hold_up = [2e-4, 2e-3, 1e-2]
    fraction = np.linspace(0.0, 1.0, 21)
    for name in PROFILES:
        values["profile_" + name] = (("profile_hold_up", "height_fraction"),
                                     np.outer(1.0 + np.arange(3), 0.1 + fraction))
    values["profile_jump_height"] = ("profile_hold_up", [50.0, 40.0, 30.0])
    values["flux_per_hold_up_c7"] = ((), 40.0)
    return xr.Dataset(values, coords={"rebound_vy": w, "profile_hold_up": profile_hold_up,
                                      "height_fraction": fraction},
                      attrs={"St": St, "Sh": Sh})


def fake_case(St=100.0, Sh=0.05):
    """A DC case dataset: five runs, one in the deposition regime, one not converged (NaN)."""
    target = np.array([2e-4, 1e-3, 2e-3, 1e-2, 4e-2])
    height = np.arange(0.5, 60.0, 1.0)
    rng = np.random.default_rng(1)
    data = {"hold_up": ("hold_up_target", target * 1.02),
            "status": ("hold_up_target", np.array([0, 0, 0, 0, 2], np.int8)),
            "deposition": ("hold_up_target", np.array([0, 0, 0, 1, 0], np.int8))}
    for name in CASE_NAMES:
        value = 1.0 + rng.random(target.size)
        value[-1] = np.nan
        data[name] = ("hold_up_target", value)
        data[name + "_err"] = ("hold_up_target", 0.05 * value)
    for name in PROFILES:
        profile = np.outer(1.0 + np.arange(target.size), np.exp(-height / 20.0))
        profile[:, -10:] = np.nan          # no particle up there
        data["dc_profile_" + name] = (("hold_up_target", "dc_profile_height"), profile)
    return xr.Dataset(data, coords={"hold_up_target": target, "dc_profile_height": height},
                      attrs={"St": St, "Sh": Sh})


def fake_run(n_jumps=400, n_bounces=600, high=True, hold_up=1.2e-2):
    """A DC run dataset with two families of jumps (or only the low one if not high)."""
    rng = np.random.default_rng(2)
    height = np.where(rng.random(n_jumps) < 0.5, rng.uniform(50, 150, n_jumps),
                      rng.lognormal(np.log(4.0), 0.4, n_jumps))
    if not high:
        height = np.minimum(height, 10.0)
    speed = 5.0 + 0.1 * height + rng.normal(0, 1, n_jumps)
    theta = rng.uniform(3.0, 40.0, n_bounces)
    v_in = rng.uniform(3.0, 20.0, n_bounces)
    ivx, ivy = v_in * np.cos(np.radians(theta)), -v_in * np.sin(np.radians(theta))
    data = {"hold_up": ((), hold_up), "hold_up_target": ((), hold_up),
            "per_jump_impact_speed": ("jump", speed),
            "per_jump_rebound_speed": ("jump", 0.7 * speed),
            "per_jump_impact_angle": ("jump", rng.uniform(5, 25, n_jumps)),
            "per_jump_rebound_angle": ("jump", rng.uniform(5, 80, n_jumps)),
            "per_jump_height": ("jump", height),
            "per_jump_length": ("jump", 20.0 * height),
            "per_jump_family": ("jump", (height >= 15.0).astype(np.int8)),
            "per_bounce_impact_vx": ("bounce", ivx), "per_bounce_impact_vy": ("bounce", ivy),
            "per_bounce_rebound_vx": ("bounce", 0.8 * ivx + rng.normal(0, 0.5, n_bounces)),
            "per_bounce_rebound_vy": ("bounce", -0.6 * ivy + rng.normal(0, 0.5, n_bounces))}
    return xr.Dataset(data, attrs={"St": 100.0, "Sh": 0.05, "family_split_height": 15.0})


def fake_law():
    theta = np.array([5.0, 10.0, 20.0, 40.0, 60.0, 90.0])
    e = 0.86 - 0.1 * np.sin(np.radians(theta))
    data = {name: ("impact_angle", e) for name in ("e", "e_vec", "e_y")}
    data.update({name + "_err": ("impact_angle", 0.01 + 0 * e) for name in ("e", "e_vec", "e_y")})
    for prefix in ("", "paper_"):
        data.update({prefix + "a": 0.86, prefix + "b": 0.1, prefix + "a_y": 1.44,
                     prefix + "b_y": 0.68})
    curve = np.linspace(1.0, 90.0, 50)
    s = np.sin(np.radians(curve))
    for name in ("law", "paper"):
        data[f"{name}_e_curve"] = ("curve_angle", 0.86 - 0.1 * s)
        data[f"{name}_e_y_curve"] = ("curve_angle", 1.44 / np.sqrt(s) - 0.68)
    return xr.Dataset(data, coords={"impact_angle": theta, "curve_angle": curve},
                      attrs={"fit_to": "e_vec"})


def fake_spin(run):
    """A spin_shots.nc-like dataset: shots at one spin and the run's binned bed impacts."""
    law = fake_law()
    get = lambda k: run[f"per_bounce_{k}"].values  # noqa: E731
    dc = binned_restitution(np.stack([get("impact_vx"), get("impact_vy")], -1),
                            np.stack([get("rebound_vx"), get("rebound_vy")], -1))
    spin = law.assign_coords(dc_angle_bin=np.arange(dc["count"].size))
    for k in ("impact_angle", "e_vec", "e_vec_err", "e_y", "e_y_err"):
        spin[f"dc_{k}"] = ("dc_angle_bin", dc[k])
    spin.attrs.update(incoming_spin=-0.9, dc_hold_up=float(run["hold_up"]))
    return spin


def legend_texts(fig):
    """The entries of the figure's legend (one, below its panels: plotting.legend_below)."""
    (legend,) = fig.legends
    return [t.get_text() for t in legend.get_texts()]


def squares(ax):
    return [ln for ln in ax.lines if ln.get_marker() == "s" and len(ln.get_xdata())]


def circles(ax):
    return [ln for ln in ax.lines if ln.get_marker() == "o" and len(ln.get_xdata())]


def check(fig, panels, tmp_path=None, name=None, formats=("pdf", "png")):
    """The panels all have data; saved (rendered) only if tmp_path is given: rendering is
    most of the time of these tests, so the figures without DC parts are not saved."""
    axes = fig.get_axes()
    assert len(axes) == panels and all(ax.has_data() for ax in axes)
    if tmp_path is None:
        plt.close(fig)
        return axes
    plotting.save(fig, [tmp_path / f"{name}.{ext}" for ext in formats], dpi=50)
    for ext in formats:
        assert (tmp_path / f"{name}.{ext}").stat().st_size > 1000
    return axes


@pytest.mark.parametrize("nn,panels", [("03", 1), ("04", 2), ("05", 2), ("06", 2)])
def test_pt_figures_with_and_without_dc(nn, panels, tmp_path):
    numeric, case = fake_numeric(), fake_case()
    analytic = numeric.copy()
    draw = getattr(pt, f"fig{nn}")
    for ax in check(draw(analytic, numeric), panels):
        assert not squares(ax)
    fig = draw(analytic, numeric, dc=case)
    assert "DC" in legend_texts(fig)
    # PDF writing takes about a second: one PDF per figure module, PNG for the others
    formats = ("pdf", "png") if nn == "03" else ("png",)
    for ax in check(fig, panels, tmp_path, f"fig{nn}_dc", formats):
        marks = squares(ax)
        assert marks
        open_marks = [ln for ln in marks if ln.get_markerfacecolor() == "none"]
        assert open_marks, "the deposition run is an open square"
        assert sum(len(ln.get_xdata()) for ln in marks) == 4   # the NaN run is left out


@pytest.mark.parametrize("nn", ["07", "08"])
def test_profiles_with_and_without_dc(nn, tmp_path):
    numeric, case = fake_numeric(), fake_case()
    draw = getattr(pt, f"fig{nn}")
    for ax in check(draw(numeric), 2):
        assert not circles(ax)
    formats = ("pdf", "png") if nn == "07" else ("png",)
    axes = check(draw(numeric, dc=case), 2, tmp_path, f"fig{nn}_dc", formats)
    for ax in axes:
        marks = circles(ax)
        # each of the three profile hold-ups has a DC run within a factor 1.5
        assert len(marks) == 3
        pt_colors = {ln.get_color() for ln in ax.lines if ln.get_linestyle() == "-"
                     and len(ln.get_xdata())}
        assert {ln.get_color() for ln in marks} <= pt_colors


def test_dc_run_near_respects_the_factor():
    case = fake_case()
    assert pt.dc_run_near(case, 2.1e-3) == 2
    assert pt.dc_run_near(case, 5e-3) is None      # 2e-3 and 1e-2 are both a factor 2 away


def test_fig14_with_and_without_dc(tmp_path):
    cases = [(100.0, 0.075), (100.0, 0.05)]
    numerics = [fake_numeric(St, Sh) for St, Sh in cases]
    analytics = [nu.copy() for nu in numerics]
    (ax,) = check(pt.fig14(numerics, analytics), 1)
    filled_before = [ln for ln in squares(ax) if ln.get_markerfacecolor() != "none"]
    assert not filled_before
    dcs = [fake_case(St, Sh) for St, Sh in reversed(cases)]      # matched by St, Sh
    (ax,) = check(pt.fig14(numerics, analytics, dcs), 1, tmp_path, "fig14_dc")
    filled = [ln for ln in squares(ax) if ln.get_markerfacecolor() != "none"]
    assert len({ln.get_color() for ln in filled}) == 2


def test_fig02_with_and_without_dc_run(tmp_path):
    law, run = fake_law(), fake_run()
    for ax in check(fig02(law), 2):
        assert not [ln for ln in squares(ax) if ln.get_markerfacecolor() != "none"]
    fig = fig02(law, fake_spin(run))
    assert any(text.startswith("DC bed impacts") for text in legend_texts(fig))
    for ax in check(fig, 2, tmp_path, "fig02_dc"):
        assert [ln for ln in squares(ax) if ln.get_markerfacecolor() != "none"]
    binned = binned_restitution(np.stack([run["per_bounce_impact_vx"], run["per_bounce_impact_vy"]], -1),
                                np.stack([run["per_bounce_rebound_vx"], run["per_bounce_rebound_vy"]], -1))
    assert binned["count"].size and np.all(binned["count"] >= 10)
    assert np.all(np.isfinite(binned["e_vec_err"])) and np.all(binned["e_y_err"] > 0)


@pytest.mark.parametrize("nn", ["09", "10", "11"])
def test_pdf_figures(nn, tmp_path):
    numeric, run = fake_numeric(), fake_run()
    formats = ("pdf", "png") if nn == "09" else ("png",)
    axes = check(getattr(dc_figs, f"fig{nn}")(run, numeric), 2, tmp_path, f"fig{nn}", formats)
    for ax in axes:
        colors = {patch.get_facecolor()[:3] for patch in ax.patches}
        assert len(colors) == 2                 # the two families
        red = [ln for ln in ax.lines if ln.get_color() == "red" and len(ln.get_xdata())]
        black = [ln for ln in ax.lines if ln.get_color() == "k"]
        assert len(red) == 1 and len(black) == 2
        # the two families together integrate to one
        area = sum(p.get_width() * p.get_height() for p in ax.patches)
        assert area == pytest.approx(1.0)
    if nn == "11":
        assert all(ax.get_xscale() == "log" for ax in axes)


def test_pdf_beyond_the_fold_has_no_pt_line():
    fig = dc_figs.fig09(fake_run(hold_up=0.2), fake_numeric())
    for ax in fig.get_axes():
        assert not [ln for ln in ax.lines if ln.get_color() == "red" and len(ln.get_xdata())]
    assert any("no stable PT" in t for t in legend_texts(fig))


def test_pdf_with_an_empty_family_or_no_jumps(tmp_path):
    numeric = fake_numeric()
    for nn in ("09", "10", "11"):
        fig = getattr(dc_figs, f"fig{nn}")(fake_run(high=False), numeric)
        for ax in fig.get_axes():
            assert len({p.get_facecolor()[:3] for p in ax.patches}) == 1
        check(fig, 2, tmp_path if nn == "11" else None, f"low_only_{nn}", ("png",))
        fig = getattr(dc_figs, f"fig{nn}")(fake_run(n_jumps=0, n_bounces=0), numeric)
        assert len(fig.get_axes()) == 2
        if nn != "10":   # rendered: an empty panel must not break the layout or log axis
            plotting.save(fig, [tmp_path / f"empty_{nn}.png"], dpi=50)
        else:
            plt.close(fig)
    fig = fig02(fake_law(), fake_spin(fake_run(n_jumps=0, n_bounces=0)))
    check(fig, 2, tmp_path, "fig02_empty", ("png",))


def test_the_fluid_torque_figure_draws_both_arms_and_the_pt(make_torque_study):
    from saltpipe.plotting.studies import switch_study

    fig = switch_study(make_torque_study())
    axes = [ax for ax in fig.axes if ax.get_visible()]
    assert len(axes) == 6
    for ax in axes[:5]:     # Q, H, L, s(0), e: both arms (error bars) and the PT (a line)
        assert len(ax.containers) == 2 and len(ax.get_lines()) >= 1
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert {"DC, no fluid torque (eq. 2.13)", "DC, Stokes fluid torque",
            "numerical PT, stable"} <= set(labels)
    plt.close(fig)


def test_the_random_bed_figure_draws_both_beds_and_both_families_pdfs(make_switch_study):
    from saltpipe.plotting.studies import MAX_PDF_PANELS, switch_study

    study = make_switch_study("random_bed")
    fig = switch_study(study)
    axes = [ax for ax in fig.axes if ax.get_visible()]
    n_pdf = min(study.sizes["hold_up_target"], MAX_PDF_PANELS)
    assert len(axes) == 3 + n_pdf                   # Q, H, L; one PDF panel per hold-up
    for ax in axes[:3]:
        assert len(ax.containers) == 2              # both beds, with error bars
    for ax in axes[3:]:                             # two families on two beds: four steps
        assert len(ax.get_lines()) == 4 and ax.get_xscale() == "log"
    labels = {t.get_text() for t in fig.legends[0].get_texts()}
    assert {"DC, regular bed", "DC, random bed"} <= labels
    assert any("random bed" in t and "geq" in t for t in labels)
    plt.close(fig)


def test_the_collisions_figure_draws_the_collision_rate_and_fraction(make_switch_study):
    from saltpipe.plotting.studies import switch_study

    fig = switch_study(make_switch_study("collisions"))
    axes = [ax for ax in fig.axes if ax.get_visible()]
    assert len(axes) == 6
    rate = axes[4].containers[1].lines[0].get_ydata()   # the binary arm's markers
    np.testing.assert_allclose(sorted(rate), [0.01, 0.02, 0.03])
    assert "collision rate" in axes[4].get_ylabel()
    plt.close(fig)
