import numpy as np
import pytest

from saltpipe.params import PAPER_REBOUND_LAW, Flow


@pytest.fixture
def law():
    return PAPER_REBOUND_LAW


@pytest.fixture
def paper_flow():
    """The paper's main case (§3): St = 100, Sh = 0.05."""
    return Flow(St=100.0, Sh=0.05)


@pytest.fixture
def make_torque_study():
    """A factory of fluid-torque study files (results/studies/fluid_torque/<case>.nc)."""
    from saltpipe import io

    def torque_study(h_ratio_stokes=0.5, e_stokes=0.90, s0_stokes=1.0):
        """A fluid-torque study file: the stable PT has H = 100, L = 5000, s(0) = 1e-3 at every
        M; the none arm H, L = the PT's, e = 1.0, s(0) = 1.5 PT; the stokes arm H, L =
        h_ratio_stokes x the PT's, e = e_stokes, s(0) = s0_stokes x the PT's."""
        M = np.array([2e-4, 1e-3, 1e-2])
        dims = ("fluid_torque", "hold_up_target")
        arms = {"none": (1.0, 1.0, 1.5), "stokes": (h_ratio_stokes, e_stokes, s0_stokes)}
        pt = {"flux": 1.0, "jump_height": 100.0, "jump_length": 5000.0, "impact_angle": 3.0,
              "impact_speed": 50.0, "particle_stress_bed": 1e-3, "e": 0.88}

        def table(fn):
            return (dims, np.array([[fn(*arms[a]) for _ in M] for a in arms]))

        data = {"hold_up": (dims, np.array([M, M])),
                "flux": table(lambda h, e, s: 1.0), "flux_err": table(lambda h, e, s: 0.01),
                "jump_height": table(lambda h, e, s: 100.0 * h), "jump_height_err": table(lambda h, e, s: 1.0),
                "jump_length": table(lambda h, e, s: 5000.0 * h), "jump_length_err": table(lambda h, e, s: 10.0),
                "particle_stress_bed": table(lambda h, e, s: 1e-3 * s),
                "particle_stress_bed_err": table(lambda h, e, s: 1e-5),
                "small_angle_e": table(lambda h, e, s: e), "small_angle_e_err": table(lambda h, e, s: 0.001),
                "small_angle_impact_spin": table(lambda h, e, s: -0.9 if e == 1.0 else -0.02),
                "small_angle_bounces": table(lambda h, e, s: 50),
                "wall_time": table(lambda h, e, s: 2.0 if e == 1.0 else 3.0),
                "frozen_fraction": table(lambda h, e, s: 0.0),
                "deposition": (dims, np.zeros((2, M.size), np.int8)),
                **{f"pt_stable_{k}": ("hold_up_target", np.full(M.size, v)) for k, v in pt.items()}}
        return io.make_dataset(data, {"fluid_torque": np.array(["none", "stokes"], dtype=object),
                                      "hold_up_target": M}, "study", {},
                               {"St": 100.0, "Sh": 0.05, "small_impact_angle": 5.0,
                                "spin_relaxation_rate": 0.6})

    return torque_study


@pytest.fixture
def check_case_file(tmp_path):
    """A check that a per-case dataset, written and read back, says its case in scalar
    coordinates (the name as in its path, St, Sh) and still in the attributes St and Sh."""
    import xarray as xr

    from saltpipe import io

    def check(ds, name, St, Sh):
        path = io.write_netcdf(ds, tmp_path / "case_file.nc")
        with xr.open_dataset(path) as back:
            back.load()
            assert {"case", "St", "Sh"} <= set(back.coords), list(back.coords)
            assert [back[k].dims for k in ("case", "St", "Sh")] == [()] * 3
            assert (back["case"].item(), back["St"].item(), back["Sh"].item()) == (name, St, Sh)
            assert (back.attrs["St"], back.attrs["Sh"]) == (St, Sh)
        return back
    return check


def _tiny_run(St, Sh, hold_up, jumps=3):
    """A DC run file's layout in little (results/dc/<case>/M<value>.nc): a flux St x M,
    `jumps` jump heights M x 1, 2, ..., on the case's coordinates and its hold_up_target."""
    from saltpipe import io

    return io.make_dataset({"flux": ((), St * hold_up),
                            "per_jump_height": ("jump", hold_up * np.arange(1.0, jumps + 1))},
                           {"jump": np.arange(jumps), "hold_up_target": hold_up},
                           "DC simulation: one run (tiny)", {"hold_up": hold_up}, case=(St, Sh))


def _tiny_dc_case(St, Sh, hold_ups):
    """A case's DC file in little (results/dc/<case>.nc): a flux St x M on its grid."""
    from saltpipe import io

    m = np.asarray(hold_ups, float)
    return io.make_dataset({"flux": ("hold_up_target", St * m), "flux_err": ("hold_up_target", m)},
                           {"hold_up_target": m}, "DC simulations of one case (tiny)", {},
                           case=(St, Sh))


@pytest.fixture
def make_run():
    """A factory of tiny DC run files (_tiny_run)."""
    return _tiny_run


@pytest.fixture
def make_dc_case():
    """A factory of tiny DC case files (_tiny_dc_case)."""
    return _tiny_dc_case


@pytest.fixture
def sweep_results(tmp_path, law):
    """A results folder of two cases, St100_Sh0.05 and St60_Sh0.05, written by saltpipe.io:
    their analytical PT families (11 members each; standing in for the numerical ones too,
    of the same layout but minutes to compute), stability files, DC runs at M = 0.001 and
    0.012 with their case files, and a fluid-torque study of the first; beside them
    trajectory.nc, which is of no case."""
    from saltpipe import io
    from saltpipe.params import AnalyticFamilyOptions
    from saltpipe.pt.analytic import analytic_family, trajectory

    root = tmp_path / "results"
    for name, (St, Sh) in {"St100_Sh0.05": (100.0, 0.05), "St60_Sh0.05": (60.0, 0.05)}.items():
        section = {"case": {"St": St, "Sh": Sh}, "rebound": {"source": "paper"}}
        family = io.analytic_family_dataset(
            analytic_family(Flow(St, Sh), law, AnalyticFamilyOptions(members=11)), section)
        for folder in ("pt_analytic", "pt_numeric"):
            io.write_netcdf(family, root / folder / f"{name}.nc")
        io.write_netcdf(io.stability_dataset(family, family, {"case": name}),
                        root / "stability" / f"{name}.nc")
        for M, value in ((1e-3, "0.001"), (1.2e-2, "0.012")):
            io.write_netcdf(_tiny_run(St, Sh, M), root / "dc" / name / f"M{value}.nc")
        io.write_netcdf(_tiny_dc_case(St, Sh, [1e-3, 1.2e-2]), root / "dc" / f"{name}.nc")
    io.write_netcdf(_tiny_dc_case(100.0, 0.05, [1e-3]),
                    root / "studies" / "fluid_torque" / "St100_Sh0.05.nc")
    io.write_netcdf(_tiny_run(100.0, 0.05, 1e-3),
                    root / "studies" / "fluid_torque" / "St100_Sh0.05" / "M0.001.nc")
    io.write_netcdf(io.trajectory_dataset(trajectory(100.0, 100.0, law, 11), 100.0, {}),
                    root / "pt_analytic" / "trajectory.nc")
    return root


@pytest.fixture(scope="session")
def short_dc_run():
    """A short DC run (St = 100, Sh = 0.05, M = 1.2e-2, 64 d, averaging 50): the result dict of
    saltpipe.dc.run.simulate, for the writers of its datasets."""
    from saltpipe.dc.run import DCOptions, simulate
    from saltpipe.dem.bed import make_bed
    from saltpipe.params import ContactLaw

    opts = DCOptions(domain_length=64.0, averaging_time=50.0, max_time=100.0, transient_min=25.0,
                     steady_window=25.0, block_time=25.0, checkpoint_interval=50.0)
    return simulate(100.0, 0.05, 1.2e-2, opts, make_bed("regular", 16), ContactLaw(), seed=1)


@pytest.fixture(scope="session")
def dem_files(tmp_path_factory):
    """The DEM stages on a tiny config, written to disk: shots, law, sensitivity, robustness."""
    from saltpipe import stages
    from saltpipe.config import validate

    out = tmp_path_factory.mktemp("rebound")
    config = validate({
        "cases": [{"St": 100, "Sh": 0.05}], "bed": {"count": 16},
        "figures": {"main_case": {"St": 100, "Sh": 0.05}, "fig14_cases": [{"St": 100, "Sh": 0.05}]},
        "impact_shots": {"angles": [5, 30, 90], "shots_per_angle": 30},
        "impact_shots_sensitivity": {"speeds": [10, 50], "angles": [5, 90], "shots_per_angle": 10},
        "impact_shots_robustness": {"stiffness": [1e6], "angles": [0.5], "speeds": [1],
                                    "speed_angles": [90], "shots": 5},
        "rebound": {"bootstrap": 5}})
    pick = lambda *keys: {k: config[k] for k in keys}  # noqa: E731
    stages.impact_shots(pick("contact", "bed", "impact_shots"), out / "shots.nc")
    stages.rebound_law(pick("rebound"), out / "shots.nc", out / "law.nc")
    stages.shot_sensitivity(pick("contact", "bed", "impact_shots", "impact_shots_sensitivity",
                                 "rebound"), out / "sensitivity.nc")
    stages.shot_robustness(pick("contact", "bed", "impact_shots", "impact_shots_robustness"),
                           out / "robustness.nc")
    return out


@pytest.fixture(scope="session")
def shot_convergence_file(tmp_path_factory):
    """The impact shots' work-precision study on a tiny config, written to disk."""
    from saltpipe import stages
    from saltpipe.config import validate

    config = validate({
        "cases": [{"St": 100, "Sh": 0.05}], "bed": {"count": 16},
        "impact_shots": {"steps_per_contact": 25, "shots_per_angle": 50},
        "shot_convergence": {"steps_per_contact": [12, 25, 50], "reference_steps_per_contact": 200,
                             "shots": 20, "shots_per_angle": [20, 50], "repeats": 3,
                             "angles": [5, 90]}})
    section = {k: config[k] for k in ("contact", "bed", "impact_shots", "shot_convergence")}
    section["rebound"] = {"fit_to": "e_vec"}
    path = tmp_path_factory.mktemp("shot_convergence") / "impact_shots.nc"
    stages.shot_convergence(section, path)
    return path


@pytest.fixture
def make_switch_study():
    """A factory of random-bed and collisions study files (results/studies/<study>/<case>.nc)
    from fake runs (tests/fakes.py): three hold-ups, the switched arm's flux 20 % higher."""
    from saltpipe import io
    from fakes import fake_dc_run, fake_pt

    def switch_study(study):
        key, labels = {"random_bed": ("bed_variant", ("regular", "random")),
                       "collisions": ("collisions", ("none", "binary"))}[study]
        rng = np.random.default_rng(3)
        arms = {}
        for i, label in enumerate(labels):
            speeds = np.concatenate([rng.lognormal(np.log(25), 0.3, 300),
                                     rng.lognormal(np.log(110), 0.2, 100)]) * (1 + 0.1 * i)
            families = np.r_[np.zeros(300, int), np.ones(100, int)]
            arms[label] = [fake_dc_run(m, "none", 100 * m * (1 + 0.2 * i), [2, 3], [1.0, 0.98], -0.9,
                                       jump_speeds=speeds, jump_families=families,
                                       attrs={key: label},
                                       extra={"collision_rate": 0.01 * i * k,
                                              "collision_jump_fraction": 0.05 * i * k}
                                       if study == "collisions" and i else None)
                           for k, m in enumerate((1e-3, 4e-3, 2e-2), start=1)]
        return io.switch_study_dataset(study, key, arms, fake_pt(), {})

    return switch_study
