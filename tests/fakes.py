"""Small fake datasets shared by several test modules: a DC run file's variables as the
studies read them, and a numerical PT family (independent of the code under test: made
here from closed forms)."""
import numpy as np
import xarray as xr

from saltpipe import io


def fake_dc_run(hold_up, torque, flux, theta_deg, e_out, spin_ratio, seed=11, flux_err=None,
                jump_speeds=(30.0, 100.0), jump_families=(0, 1), attrs=None, extra=None):
    """A DC run file's variables as the study reads them: its bounces all at the impact
    angles theta_deg with speed 10 and rebound speed e_out * 10, arriving with
    omega r / xi_x = spin_ratio; its jumps with the impact speeds jump_speeds, in the
    families jump_families (1: high); attrs: the run's attributes beside St, Sh and
    fluid_torque = torque (e.g. bed_variant, collisions); extra: more scalar variables."""
    theta = np.radians(np.asarray(theta_deg, float))
    ivx, ivy = 10 * np.cos(theta), -10 * np.sin(theta)
    d = np.full(theta.size, 1.0)
    data = {"hold_up_target": ((), hold_up), "hold_up": ((), 1.01 * hold_up),
            "status": ((), 0), "wall_time": ((), 2.0), "contact_steps": ((), 10),
            "flight_steps": ((), 20), "deposition": ((), 0), "frozen_fraction": ((), 0.0),
            "seed": ((), seed), "jump_count": ((), 100),
            "high_family_fraction": ((), float(np.mean(jump_families))),
            "per_jump_impact_speed": ("jump", np.asarray(jump_speeds, float)),
            "per_jump_family": ("jump", np.asarray(jump_families, np.int8)),
            **{k: ((), v) for k, v in (extra or {}).items()},
            **{f"{q}{s}": ((), v) for q, base in (("flux", flux), ("jump_height", 50.0),
                                                  ("jump_length", 3000.0), ("impact_angle", 5.0),
                                                  ("impact_speed", 60.0),
                                                  ("particle_stress_bed", 1e-3))
               for s, v in (("", base), ("_err", 0.01 * base))},
            **({} if flux_err is None else {"flux_err": ((), flux_err)}),
            "per_bounce_impact_vx": ("bounce", ivx), "per_bounce_impact_vy": ("bounce", ivy),
            "per_bounce_rebound_vx": ("bounce", 10 * np.asarray(e_out) * np.cos(theta)),
            "per_bounce_rebound_vy": ("bounce", 10 * np.asarray(e_out) * np.sin(theta)),
            "per_bounce_impact_spin": ("bounce", spin_ratio * ivx / (0.5 * d)),
            "per_bounce_diameter": ("bounce", d)}
    return io.make_dataset(data, {"bounce": np.arange(theta.size),
                                  "jump": np.arange(len(jump_speeds))}, "DC run", {},
                           {"St": 100.0, "Sh": 0.05, "fluid_torque": torque,
                            "family_split_height": 15.0, **(attrs or {})})


def fake_pt(hold_ups=(1e-4, 1e-3, 1e-2, 6e-2), stable=(1, 1, 1, 0)):
    m = np.asarray(hold_ups, float)
    names = ("flux", "jump_height", "jump_length", "impact_angle", "impact_speed",
             "particle_stress_bed", "e")
    data = {n: ("rebound_vy", 100.0 * m * (k + 1)) for k, n in enumerate(names)}
    data.update(hold_up=("rebound_vy", m), stable=("rebound_vy", np.asarray(stable, np.int8)))
    return xr.Dataset(data, coords={"rebound_vy": np.arange(m.size, dtype=float)[::-1]})


