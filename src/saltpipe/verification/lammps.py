"""The impact shots checked by an independent DEM code: LAMMPS's granular pair style.

(Over 500 lines: one driver — input writer, runner, output parser, paired statistics,
table and command line — for one check; each part is tested on its own.)

The same shots (start states from saltpipe.dem.shots.initial_states, drawn from the same
seeded streams as shots.campaign) are run by saltpipe and by LAMMPS (`lmp`, GRANULAR
package), and the per-angle restitution of both is compared shot by shot.

LAMMPS's model (pair_style gran/hooke, fix nve/sphere, fix freeze, 2d):
- pair_style gran/hooke k_n 0 gamma_n/m gamma_t/m mu 1: LAMMPS multiplies the damping
  coefficients by the pair's effective mass, which is the moving sphere's own mass m when
  its partner belongs to a `fix freeze` group (the bed). saltpipe's damping is in units
  of m, so with m = 1 the numbers are the same; a head-on shot on top of a bed sphere
  checks it against the closed form e_n = contact.normal_restitution(k_n, gamma_n, m)
  (0.914; a free pair's effective mass m/2 would give 0.880). Kt = 0 (gran/hooke has no
  tangential spring), dampflag 1 (tangential damping on), and no limit_damping: the
  dashpot may pull at the end of a contact, as in saltpipe.
- the friction bound is mu |f_n|: saltpipe runs with friction_bound = "absolute" for the
  comparison, and with its default mu max(f_n, 0) on the same shots for the bound's effect;
- a contact starts at whatever overlap the step lands on (saltpipe lands a step on the
  first touch): LAMMPS's error is first order in dt, and is measured by running it at two
  time steps, t_c/100 and t_c/200, on the same shots;
- the sphere's mass is set explicitly (`set type 1 mass`; the data file's density gives
  the same mass, and the mass LAMMPS used is read back) and fix nve/sphere's inertia is
  0.4 m r^2 = 0.1 m d^2 (no `disc` keyword), saltpipe's I = m d^2 / 10;
- the bed spheres are immobile (fix freeze, not integrated), the box periodic in x over
  the bed period, z thin and periodic (dimension 2, fix enforce2d).

Measurement, exact in both codes: the velocity with which a shot's centre rises through
a level above the bed's reach (`measurement_level`) after its last contact, where the
flight is ballistic. saltpipe: its rebound state after the last contact propagated to the
level in closed form. LAMMPS: every shot is integrated (a dynamic group) until the step
at which it is above the level and moving up; it is then no longer integrated, so its
final state is that of the crossing step, which is free flight (velocity Verlet is exact
under constant gravity) and is propagated back to the level in closed form. A shot that
leaves the group keeps the half-step velocity v(t + dt/2) of its last step (the group is
updated after the position update, before the second half-kick): the state at that step
is v - g dt/2 (`lammps_crossing`, checked by a test at a large step). LAMMPS halts when
every shot has crossed, or after `max_time`. A shot that does not cross in either code
(its rebound's apex below the level, or still bouncing at max_time) is left out of both:
the comparison is paired. The impact velocity of both is the nominal one, the shot's
velocity at its planned first touch, v (cos theta, -sin theta).

Per angle: e = <|v_out|/|v_in|>, e_vec = |<v_out>| / <|v_in|>, e_y = -<v_y,out>/<v_y,in>,
and the paired difference of saltpipe from LAMMPS extrapolated to dt -> 0 with its
standard error from the per-shot differences (delta method for the ratios of means:
`paired_difference`). LAMMPS's contacts start at whatever overlap its step lands on, so
its error is first order in dt: halving dt halves it, and the change |LAMMPS(t_c/100) -
LAMMPS(t_c/200)| is the error that remains at t_c/200 (measured: saltpipe - LAMMPS(t_c/200)
equals that change to a few per cent at every angle). Compared with LAMMPS(t_c/200) itself,
the rule below would then hold with no margin at all, and fail on half the samples; each
shot's LAMMPS velocity is therefore extrapolated (Richardson, first order: 2 v(t_c/200) -
v(t_c/100)). A row passes if |difference| <= 3 SE + |LAMMPS(t_c/100) - LAMMPS(t_c/200)|,
the last term a bound on what the extrapolation leaves of LAMMPS's time-step error. saltpipe's compared run is at n_c = 400
(verification.saltpipe_steps_per_contact), where its own error (second order) is below
1e-5: at the configured n_c = 50 it reaches 2e-4 in e_vec at 90 deg and 6e-4 in e_y at
3 deg, more than the comparison resolves; that run's difference is reported beside.

    python -m saltpipe.verification.lammps [--configfile config/ci.yaml] [--shots 500]
"""
from __future__ import annotations

import argparse
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ..dem.bed import Bed
from ..dem.bounce import STATUS_OK, shoot_many
from ..dem.contact import normal_restitution
from ..dem.contact import time_step as contact_step
from ..dem.shots import LEAD_DISTANCE, SHOT_RADIUS, initial_states, time_step
from ..params import ContactLaw, ShotOptions

#: mass of the shot [m] (a unit-diameter sphere) and of each bed sphere (irrelevant: frozen)
SHOT_MASS = 1.0
BED_MASS = 1.0
#: LAMMPS time steps per contact time t_c: the two runs whose change is LAMMPS's dt error
LAMMPS_STEPS_PER_CONTACT = (100, 200)
#: height of the measurement level above the bed's reach (bed.top + r) [d]
LEVEL_CLEARANCE = 0.02
#: LAMMPS stops after this much simulated time if some shot has not crossed the level
MAX_TIME = 0.5
#: LAMMPS's halt condition (every shot has crossed) is checked every this many steps
HALT_EVERY = 20
#: saltpipe's time steps per contact in the compared run: its own error (second order) is
#: below 1e-5 there, far below what the comparison resolves (the configured n_c, 50 by
#: default, has errors up to 2e-4: its difference is reported beside)
SALTPIPE_STEPS_PER_CONTACT = 400
QUANTITIES = ("e", "e_vec", "e_y")


class LammpsNotFound(RuntimeError):
    """No LAMMPS executable: the message says how to get one."""


class LammpsFailed(RuntimeError):
    """LAMMPS ran but failed: the message holds the end of its log."""


def find_lammps(executable: str | None = None) -> str:
    """The path of the LAMMPS executable (`executable`, else $SALTPIPE_LMP, else `lmp` on
    PATH); LammpsNotFound if there is none."""
    name = executable or os.environ.get("SALTPIPE_LMP") or "lmp"
    path = shutil.which(name)
    if path is None:
        raise LammpsNotFound(
            f"LAMMPS executable {name!r} not found on PATH: install LAMMPS with its GRANULAR "
            f"package (Debian/Ubuntu: apt-get install lammps) or name the executable "
            f"(--lmp PATH, or SALTPIPE_LMP)")
    return path


def lammps_version(lmp: str) -> str:
    """The version line LAMMPS prints (e.g. '29 Sep 2021 - Update 2')."""
    out = subprocess.run([lmp, "-h"], capture_output=True, text=True, timeout=30).stdout
    m = re.search(r"Large-scale Atomic/Molecular Massively Parallel Simulator - (.+)", out)
    return m.group(1).strip() if m else "unknown"


def measurement_level(bed: Bed, clearance: float = LEVEL_CLEARANCE) -> float:
    """Height at which both codes measure the rebound: above the bed's reach."""
    return bed.top + SHOT_RADIUS + clearance


def lammps_time_step(law: ContactLaw, steps_per_contact: int) -> float:
    """dt = t_c / n, t_c the normal contact time of the shot on an immobile bed sphere."""
    return contact_step(law.k_n, law.gamma_n, steps_per_contact, SHOT_MASS)


# --- LAMMPS input -------------------------------------------------------------------------
def _g(x: float) -> str:
    return repr(float(x))


def sphere_density(diameter, mass):
    """LAMMPS's atom_style sphere takes a density: mass / (pi d^3 / 6)."""
    return np.asarray(mass, float) / (math.pi / 6.0 * np.asarray(diameter, float) ** 3)


def box_height(bed: Bed, level: float) -> tuple[float, float]:
    """ylo, yhi: from below the bed to above the level (a shot is frozen just above it)."""
    return float(np.min(bed.y - bed.radius)) - 0.5, level + 1.0


def write_data(path, bed: Bed, x, y, vx, vy, w, level: float) -> None:
    """LAMMPS data file (atom_style sphere): the bed spheres (type 2, ids 1..n_bed) and
    the shots (type 1, ids n_bed + 1..), x wrapped into the periodic box [0, period)."""
    x = np.mod(np.asarray(x, float), bed.period)
    x = np.where(x >= bed.period, x - bed.period, x)
    nb, ns = bed.x.size, x.size
    ylo, yhi = box_height(bed, level)
    lines = ["saltpipe impact shots: bed spheres (type 2) and shots (type 1)", "",
             f"{nb + ns} atoms", "2 atom types", "",
             f"0.0 {_g(bed.period)} xlo xhi", f"{_g(ylo)} {_g(yhi)} ylo yhi",
             "-0.5 0.5 zlo zhi", "", "Atoms # sphere", ""]
    bed_d = 2.0 * bed.radius
    bed_rho = sphere_density(bed_d, BED_MASS)
    for j in range(nb):
        lines.append(f"{j + 1} 2 {_g(bed_d[j])} {_g(bed_rho[j])} {_g(bed.x[j])} {_g(bed.y[j])} 0.0")
    rho = float(sphere_density(2.0 * SHOT_RADIUS, SHOT_MASS))
    for i in range(ns):
        lines.append(f"{nb + i + 1} 1 {_g(2.0 * SHOT_RADIUS)} {_g(rho)} {_g(x[i])} {_g(y[i])} 0.0")
    lines += ["", "Velocities", ""]
    for j in range(nb):
        lines.append(f"{j + 1} 0.0 0.0 0.0 0.0 0.0 0.0")
    for i in range(ns):
        lines.append(f"{nb + i + 1} {_g(vx[i])} {_g(vy[i])} 0.0 0.0 0.0 {_g(w[i])}")
    Path(path).write_text("\n".join(lines) + "\n")


def pair_style(law: ContactLaw) -> str:
    """gran/hooke with saltpipe's law: damping per unit effective mass (the shot's own mass
    against the frozen bed), no tangential spring, tangential damping on."""
    return (f"pair_style gran/hooke {_g(law.k_n)} 0.0 {_g(law.gamma_n / SHOT_MASS)} "
            f"{_g(law.gamma_t / SHOT_MASS)} {_g(law.mu)} 1")


def write_input(path, data_file: str, dump_file: str, law: ContactLaw, dt: float,
                level: float, max_steps: int) -> None:
    """LAMMPS input: read the data, integrate every shot until it rises through the level
    (then it is frozen), halt when all have, write the shots' final states."""
    text = f"""# saltpipe impact shots in LAMMPS (saltpipe.verification.lammps)
units           lj
dimension       2
boundary        p f p
atom_style      sphere
comm_modify     vel yes
read_data       {data_file}
set             type 1 mass {_g(SHOT_MASS)}
set             type 2 mass {_g(BED_MASS)}
group           shots type 1
group           bed type 2
{pair_style(law)}
pair_coeff      * *
neighbor        0.3 bin
neigh_modify    delay 0 every 1 check yes exclude type 1 1 exclude type 2 2
# a shot is integrated until it is above the level and moving up: then it leaves the
# dynamic group and keeps the state of that step
variable        flying atom "y < {_g(level)} || vy < 0.0"
group           flying dynamic shots var flying every 1
fix             integrate flying nve/sphere
fix             gravity shots gravity 1.0 vector 0 -1 0
fix             bed bed freeze
fix             plane all enforce2d
variable        left equal count(flying)
fix             halt all halt {HALT_EVERY} v_left == 0 error continue
timestep        {_g(dt)}
thermo_style    custom step v_left
thermo          {max(max_steps, 1)}
run             {max_steps}
write_dump      shots custom {dump_file} id x y vx vy omegaz mass radius modify format float %.17g sort id
"""
    Path(path).write_text(text)


# --- running it ---------------------------------------------------------------------------
@dataclass
class LammpsRun:
    """Final states of the shots of one LAMMPS run (in shot order) and its cost."""

    x: np.ndarray
    y: np.ndarray
    vx: np.ndarray
    vy: np.ndarray     # as LAMMPS holds it: for a frozen shot, v(t + dt/2) of its last step
    w: np.ndarray
    dt: float
    steps: int
    wall_time: float   # the lmp process, start-up included
    loop_time: float   # LAMMPS's own timing of the run


def run_lammps(bed: Bed, law: ContactLaw, x, y, vx, vy, w, dt: float, level: float,
               max_time: float = MAX_TIME, lmp: str | None = None, workdir=None,
               timeout: float = 600.0) -> LammpsRun:
    """Run the shots (start states x, y, vx, vy, w) in one LAMMPS process; `workdir`
    keeps the input, data, log and dump (else a temporary folder is used)."""
    lmp = find_lammps(lmp)
    n = np.asarray(x).size
    with tempfile.TemporaryDirectory(prefix="saltpipe-lammps-") as tmp:
        where = Path(workdir) if workdir is not None else Path(tmp)
        where.mkdir(parents=True, exist_ok=True)
        write_data(where / "shots.data", bed, x, y, vx, vy, w, level)
        write_input(where / "in.shots", "shots.data", "final.dump", law, dt, level,
                    int(math.ceil(max_time / dt)))
        env = {**os.environ, "OMP_NUM_THREADS": "1"}
        start = time.perf_counter()
        proc = subprocess.run([lmp, "-in", "in.shots", "-log", "log.lammps", "-screen", "none",
                               "-nocite"], cwd=where, capture_output=True, text=True,
                              env=env, timeout=timeout)
        wall = time.perf_counter() - start
        log = (where / "log.lammps").read_text() if (where / "log.lammps").exists() else ""
        if proc.returncode != 0 or not (where / "final.dump").exists():
            tail = "\n".join((log or proc.stdout + proc.stderr).splitlines()[-15:])
            raise LammpsFailed(f"LAMMPS ({lmp}) failed with exit code {proc.returncode}:\n{tail}")
        lines = (where / "final.dump").read_text().splitlines()
    head = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    cols = lines[head].split()[2:]
    table = np.array([[float(v) for v in line.split()] for line in lines[head + 1:]])
    table = table[np.argsort(table[:, cols.index("id")])]
    if table.shape[0] != n:
        raise LammpsFailed(f"LAMMPS wrote {table.shape[0]} shots, {n} expected")
    loops = re.findall(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps", log)
    loop_time, steps = (float(loops[-1][0]), int(loops[-1][1])) if loops else (math.nan, -1)
    c = {k: table[:, cols.index(k)] for k in ("x", "y", "vx", "vy", "omegaz", "mass", "radius")}
    if not (np.allclose(c["mass"], SHOT_MASS, rtol=1e-12)
            and np.allclose(c["radius"], SHOT_RADIUS, rtol=1e-12)):
        raise LammpsFailed(f"LAMMPS's shots have masses {np.unique(c['mass'])} and radii "
                           f"{np.unique(c['radius'])}, not {SHOT_MASS} and {SHOT_RADIUS}")
    return LammpsRun(c["x"], c["y"], c["vx"], c["vy"], c["omegaz"], dt, steps, wall, loop_time)


def lammps_crossing(run: LammpsRun, level: float):
    """Velocity (n, 2) at which each shot rose through the level, and whether it did.
    A frozen shot holds x, y at its last step and v(t + dt/2): the state at that step is
    v_y - dt/2 (gravity 1), and the crossing, in the free flight before it, has
    v_y = sqrt(v_y^2 + 2 (y - level))."""
    crossed = (run.y >= level) & (run.vy >= 0.0)
    vy_step = run.vy - 0.5 * run.dt
    vy = np.sqrt(np.maximum(vy_step**2 + 2.0 * (run.y - level), 0.0))
    v = np.where(crossed[:, None], np.column_stack([run.vx, vy]), np.nan)
    return v, crossed


def saltpipe_crossing(status, rebound, rebound_position, level: float):
    """Velocity (n, 2) at which each shot's flight after its last contact rises through
    the level, and whether it does (status ok, moving up, apex above the level)."""
    vx, vy, y = rebound[:, 0], rebound[:, 1], rebound_position[:, 1]
    disc = vy**2 - 2.0 * (level - y)
    crossed = (status == STATUS_OK) & (vy > 0.0) & (disc >= 0.0) & (y <= level)
    v = np.where(crossed[:, None], np.column_stack([vx, np.sqrt(np.maximum(disc, 0.0))]),
                 np.nan)
    return v, crossed


def run_saltpipe(bed: Bed, law: ContactLaw, options: ShotOptions, starts, level: float):
    """saltpipe's shots from the same start states: crossing velocity, crossed, wall time
    of the kernel (compiled beforehand)."""
    args = (SHOT_RADIUS, bed.x, bed.y, bed.radius, bed.period, law.kernel_array(),
            time_step(law, options), options.max_contact_steps)
    shoot_many(starts.x[:1], starts.y[:1], starts.vx[:1], starts.vy[:1], starts.w[:1], *args)
    start = time.perf_counter()
    status, _, rebound, _, _, _, rebound_pos = shoot_many(
        starts.x, starts.y, starts.vx, starts.vy, starts.w, *args)
    wall = time.perf_counter() - start
    v, crossed = saltpipe_crossing(status, rebound, rebound_pos, level)
    return v, crossed, wall


# --- statistics ---------------------------------------------------------------------------
def restitution(v_in, v_out) -> dict:
    """e, e_vec, e_y of one code's shots (arrays (n, 2))."""
    speed_in = np.hypot(v_in[:, 0], v_in[:, 1])
    return {"e": float(np.mean(np.hypot(v_out[:, 0], v_out[:, 1]) / speed_in)),
            "e_vec": float(np.hypot(*v_out.mean(axis=0)) / speed_in.mean()),
            "e_y": float(-v_out[:, 1].mean() / v_in[:, 1].mean())}


def paired_difference(v_in, a_out, b_out) -> dict:
    """Quantity -> (difference a - b, its standard error) over paired shots (rows of the
    (n, 2) arrays: the same shot in codes a and b). e is a mean of per-shot ratios: the
    SE is that of the per-shot differences. e_vec and e_y are ratios of means: the SE is
    the delta method's, from each shot's influence on the difference (linearised about
    the means), so that what the two codes' shots share cancels."""
    n = v_in.shape[0]
    speed = np.hypot(v_in[:, 0], v_in[:, 1])
    out = {}
    d = (np.hypot(a_out[:, 0], a_out[:, 1]) - np.hypot(b_out[:, 0], b_out[:, 1])) / speed
    out["e"] = (float(d.mean()), float(d.std(ddof=1) / math.sqrt(n)))
    # e_vec = |<a>| / <s>
    ma, mb, ms = a_out.mean(axis=0), b_out.mean(axis=0), speed.mean()
    na, nb = np.hypot(*ma), np.hypot(*mb)
    diff = (na - nb) / ms
    infl = (((a_out - ma) @ (ma / na)) - ((b_out - mb) @ (mb / nb))) / ms - diff * (speed - ms) / ms
    out["e_vec"] = (float(diff), float(infl.std(ddof=1) / math.sqrt(n)))
    # e_y = -<a_y> / <v_y,in>
    my_in = v_in[:, 1].mean()
    dy = a_out[:, 1] - b_out[:, 1]
    diff = -dy.mean() / my_in
    infl = -(dy - dy.mean()) / my_in - diff * (v_in[:, 1] - my_in) / my_in
    out["e_y"] = (float(diff), float(infl.std(ddof=1) / math.sqrt(n)))
    return out


# --- the cross-check ----------------------------------------------------------------------
@dataclass
class _Starts:
    x: np.ndarray
    y: np.ndarray
    vx: np.ndarray
    vy: np.ndarray
    w: np.ndarray


def head_on(bed: Bed, law: ContactLaw, speed: float,
            steps_per_contact=LAMMPS_STEPS_PER_CONTACT, lmp: str | None = None,
            level: float | None = None,
            saltpipe_steps_per_contact: int = SALTPIPE_STEPS_PER_CONTACT) -> dict:
    """A vertical shot on top of the highest bed sphere: its normal restitution (upward
    speed back at the touch height over the impact speed) from both codes against the
    closed form of the linear spring-dashpot on an immobile sphere, whose effective mass
    is the shot's; with a free pair's effective mass (m/2) it would be 0.880 instead of
    0.914: the check of LAMMPS's damping mapping. LAMMPS's error is first order in dt, so
    at the fine step it is about |LAMMPS(coarse) - LAMMPS(fine)|; the shot passes if
    |LAMMPS(fine) - e_n| <= 2 |LAMMPS(coarse) - LAMMPS(fine)| (twice: what is not first
    order). (One shot, not several at spread contact onsets: with dt = t_c/n exactly, a
    head-on contact lasts n steps, so its end lands at the phase of its start, and one
    onset phase in a step gives an outlier of +1.5e-3 at t_c/100.)"""
    level = measurement_level(bed) if level is None else level
    steps = tuple(int(n) for n in steps_per_contact)
    k = int(np.argmax(bed.y + bed.radius))
    touch_y = bed.y[k] + bed.radius[k] + SHOT_RADIUS
    lead = LEAD_DISTANCE / speed
    starts = _Starts(np.array([bed.x[k]]), np.array([touch_y + speed * lead - 0.5 * lead**2]),
                     np.zeros(1), np.array([-speed + lead]), np.zeros(1))

    def e_n(v, crossed):   # upward speed back at the touch height / impact speed
        if not crossed[0]:
            return math.nan
        return float(math.sqrt(v[0, 1] ** 2 + 2.0 * (level - touch_y)) / speed)

    opts = ShotOptions(steps_per_contact=saltpipe_steps_per_contact,
                       max_contact_steps=100 * saltpipe_steps_per_contact)
    v, crossed, _ = run_saltpipe(bed, replace(law, friction_bound="absolute"), opts, starts,
                                 level)
    closed = normal_restitution(law.k_n, law.gamma_n, SHOT_MASS)
    result = {"closed_form": closed,
              "free_pair": normal_restitution(law.k_n, law.gamma_n, SHOT_MASS / 2.0),
              "saltpipe": e_n(v, crossed), "lammps": {}}
    for n in steps:
        run = run_lammps(bed, law, starts.x, starts.y, starts.vx, starts.vy, starts.w,
                         lammps_time_step(law, n), level, lmp=lmp)
        result["lammps"][n] = e_n(*lammps_crossing(run, level))
    fine, coarse = result["lammps"][max(steps)], result["lammps"][min(steps)]
    result["allowed"] = 2.0 * abs(coarse - fine)
    result["passed"] = bool(abs(fine - closed) <= result["allowed"])
    return result


def extrapolated_to_zero_step(fine, coarse, ratio: float):
    """First-order Richardson extrapolation to dt -> 0 of values at two steps, the fine
    one `ratio` times smaller: (ratio fine - coarse) / (ratio - 1); exact when the error is
    proportional to dt."""
    return (ratio * np.asarray(fine, float) - np.asarray(coarse, float)) / (ratio - 1.0)


def cross_check(bed: Bed, law: ContactLaw, options: ShotOptions, speed: float, angles,
                count: int, seed: int, lmp: str | None = None,
                steps_per_contact=LAMMPS_STEPS_PER_CONTACT,
                saltpipe_steps_per_contact: int = SALTPIPE_STEPS_PER_CONTACT,
                max_time: float = MAX_TIME, incoming_spin: float = 0.0,
                progress=None) -> dict:
    """The cross-check at each angle (`count` shots each, streams (seed, angle index) as
    shots.campaign): LAMMPS at each t_c/n of steps_per_contact; saltpipe at
    saltpipe_steps_per_contact (the compared run: converged, so that the difference
    measures the codes) and at options.steps_per_contact (the configured run: its
    difference is reported beside, with the same rule, for information).
    Returns a dict of arrays over (angle, quantity[, LAMMPS n]) (saltpipe.io's
    lammps_verification_dataset names them) and the head-on check."""
    lmp = find_lammps(lmp)
    steps = tuple(int(n) for n in steps_per_contact)
    fine, coarse = steps.index(max(steps)), steps.index(min(steps))
    level = measurement_level(bed)
    check = ShotOptions(steps_per_contact=int(saltpipe_steps_per_contact),
                        max_contact_steps=max(options.max_contact_steps,
                                              100 * int(saltpipe_steps_per_contact)),
                        clearance=options.clearance)
    absolute = replace(law, friction_bound="absolute")
    positive = replace(law, friction_bound="positive")
    na, nq, nn = len(angles), len(QUANTITIES), len(steps)
    nan = lambda *shape: np.full(shape, np.nan)  # noqa: E731
    ratio = steps[fine] / steps[coarse]     # (2: the two LAMMPS steps t_c/100, t_c/200)
    r = {"saltpipe": nan(na, nq), "lammps": nan(na, nq, nn), "lammps_extrapolated": nan(na, nq),
         "difference": nan(na, nq),
         "difference_err": nan(na, nq), "lammps_dt_error": nan(na, nq),
         "saltpipe_configured": nan(na, nq), "configured_difference": nan(na, nq),
         "configured_difference_err": nan(na, nq),
         "saltpipe_positive_bound": nan(na, nq), "friction_bound_effect": nan(na, nq),
         "friction_bound_effect_err": nan(na, nq),
         "shots_paired": np.zeros(na, dtype=np.int64),
         "shots_uncrossed_saltpipe": np.zeros(na, dtype=np.int64),
         "shots_uncrossed_lammps": np.zeros((na, nn), dtype=np.int64),
         "saltpipe_wall_time": nan(na), "saltpipe_check_wall_time": nan(na),
         "lammps_wall_time": nan(na, nn), "lammps_steps": np.zeros((na, nn), dtype=np.int64)}
    for i, angle in enumerate(angles):
        rng = np.random.default_rng([seed, i])
        st = initial_states(bed, speed, float(angle), count, rng, options.clearance,
                            incoming_spin)
        theta = math.radians(angle)
        v_nominal = np.array([0.0 if angle == 90.0 else speed * math.cos(theta),
                              -speed * math.sin(theta)])
        v_s, ok_s, r["saltpipe_check_wall_time"][i] = run_saltpipe(bed, absolute, check, st, level)
        v_c, ok_c, r["saltpipe_wall_time"][i] = run_saltpipe(bed, absolute, options, st, level)
        v_p, ok_p, _ = run_saltpipe(bed, positive, check, st, level)
        v_l, ok_l = [], []
        for j, n in enumerate(steps):
            run = run_lammps(bed, law, st.x, st.y, st.vx, st.vy, st.w,
                             lammps_time_step(law, n), level, max_time, lmp)
            v, ok = lammps_crossing(run, level)
            v_l.append(v)
            ok_l.append(ok)
            r["lammps_wall_time"][i, j], r["lammps_steps"][i, j] = run.wall_time, run.steps
            r["shots_uncrossed_lammps"][i, j] = int(np.count_nonzero(~ok))
        r["shots_uncrossed_saltpipe"][i] = int(np.count_nonzero(~ok_s))
        paired = ok_s & ok_c & np.logical_and.reduce(ok_l)
        m = int(np.count_nonzero(paired))
        r["shots_paired"][i] = m
        if m >= 2:
            v_in = np.tile(v_nominal, (m, 1))
            ours, conf = restitution(v_in, v_s[paired]), restitution(v_in, v_c[paired])
            theirs = [restitution(v_in, v[paired]) for v in v_l]
            # first-order Richardson extrapolation of each shot's LAMMPS rebound to dt -> 0
            v_ext = extrapolated_to_zero_step(v_l[fine][paired], v_l[coarse][paired], ratio)
            extrapolated = restitution(v_in, v_ext)
            diff = paired_difference(v_in, v_s[paired], v_ext)
            diff_conf = paired_difference(v_in, v_c[paired], v_ext)
            for q, name in enumerate(QUANTITIES):
                r["saltpipe"][i, q], r["saltpipe_configured"][i, q] = ours[name], conf[name]
                r["lammps"][i, q] = [t[name] for t in theirs]
                r["lammps_extrapolated"][i, q] = extrapolated[name]
                r["difference"][i, q], r["difference_err"][i, q] = diff[name]
                r["configured_difference"][i, q], r["configured_difference_err"][i, q] = diff_conf[name]
                r["lammps_dt_error"][i, q] = abs(theirs[coarse][name] - theirs[fine][name])
        both = ok_s & ok_p
        if np.count_nonzero(both) >= 2:
            v_in = np.tile(v_nominal, (int(np.count_nonzero(both)), 1))
            pos = restitution(v_in, v_p[both])
            effect = paired_difference(v_in, v_p[both], v_s[both])
            for q, name in enumerate(QUANTITIES):
                r["saltpipe_positive_bound"][i, q] = pos[name]
                r["friction_bound_effect"][i, q], r["friction_bound_effect_err"][i, q] = effect[name]
        if progress is not None:
            progress(i + 1, na, float(angle))
    r["allowed"] = 3.0 * r["difference_err"] + r["lammps_dt_error"]
    r["passed"] = (np.abs(r["difference"]) <= r["allowed"]).astype(np.int8)
    r["configured_allowed"] = 3.0 * r["configured_difference_err"] + r["lammps_dt_error"]
    r["configured_passed"] = (np.abs(r["configured_difference"])
                              <= r["configured_allowed"]).astype(np.int8)
    r.update(angles=np.asarray(angles, float), quantities=QUANTITIES,
             steps_per_contact=np.array(steps),
             time_steps=np.array([lammps_time_step(law, n) for n in steps]),
             saltpipe_steps_per_contact=int(saltpipe_steps_per_contact),
             configured_steps_per_contact=int(options.steps_per_contact), level=level,
             speed=float(speed), shots_per_angle=int(count), seed=int(seed),
             max_time=float(max_time), lammps_version=lammps_version(lmp),
             head_on=head_on(bed, law, speed, steps, lmp, level,
                             saltpipe_steps_per_contact=int(saltpipe_steps_per_contact)))
    return r


def passed(result: dict) -> bool:
    """Every row of the table passes (and had paired shots), and so does the head-on shot."""
    return bool(np.all(result["passed"] == 1) and result["head_on"]["passed"])


def _pm(x, err) -> str:
    return f"{x:+.2e} +- {err:.1e}"


def format_table(result: dict) -> str:
    """The cross-check as text: one row per (angle, quantity), the friction-bound effect,
    the head-on check and both codes' wall times."""
    steps = list(result["steps_per_contact"])
    fine, coarse = steps.index(max(steps)), steps.index(min(steps))
    nc, conf = result["saltpipe_steps_per_contact"], result["configured_steps_per_contact"]
    lines = [f"LAMMPS {result['lammps_version']} against saltpipe: {result['shots_per_angle']} "
             f"shots per angle at speed {result['speed']:g}, rebound measured where it rises "
             f"through y = {result['level']:.4g}; paired: the shots that cross in every run",
             f"difference = saltpipe(t_c/{nc}) - LAMMPS extrapolated to dt -> 0 (first order, "
             f"from t_c/{steps[coarse]} and t_c/{steps[fine]}: column dt->0); allowed = 3 SE + "
             f"|LAMMPS(t_c/{steps[coarse]}) - LAMMPS(t_c/{steps[fine]})|; the last two columns: "
             f"saltpipe at its configured t_c/{conf}, same rule (for information)", "",
             f"{'angle':>5} {'quantity':>8} {'saltpipe':>9} "
             + " ".join(f"{'LAMMPS/' + str(n):>10}" for n in steps) + f" {'dt->0':>9}"
             + f" {'difference +- SE':>19} {'allowed':>8} {'':>4} {'paired':>6}"
             f" {'saltpipe/' + str(conf):>11} {'difference +- SE':>19} {'':>4}"]
    for i, angle in enumerate(result["angles"]):
        for q, name in enumerate(result["quantities"]):
            lines.append(
                f"{angle:>5g} {name:>8} {result['saltpipe'][i, q]:>9.5f} "
                + " ".join(f"{result['lammps'][i, q, j]:>10.5f}" for j in range(len(steps)))
                + f" {result['lammps_extrapolated'][i, q]:>9.5f}"
                + f" {_pm(result['difference'][i, q], result['difference_err'][i, q]):>19}"
                f" {result['allowed'][i, q]:>8.1e} {'pass' if result['passed'][i, q] else 'FAIL':>4}"
                f" {result['shots_paired'][i]:>6} {result['saltpipe_configured'][i, q]:>11.5f}"
                f" {_pm(result['configured_difference'][i, q], result['configured_difference_err'][i, q]):>19}"
                f" {'pass' if result['configured_passed'][i, q] else 'fail':>4}")
    lines += ["", f"friction bound (saltpipe, t_c/{nc}, the same shots): default mu max(f_n, 0) "
              "against LAMMPS's mu |f_n|",
              f"{'angle':>5} {'quantity':>8} {'max(f_n,0)':>10} {'|f_n|':>9} {'effect +- SE':>19}"]
    for i, angle in enumerate(result["angles"]):
        for q, name in enumerate(result["quantities"]):
            lines.append(f"{angle:>5g} {name:>8} {result['saltpipe_positive_bound'][i, q]:>10.5f} "
                         f"{result['saltpipe'][i, q]:>9.5f} "
                         f"{_pm(result['friction_bound_effect'][i, q], result['friction_bound_effect_err'][i, q]):>19}")
    h = result["head_on"]
    lines += ["", f"head-on shot on top of a bed sphere: e_n closed form "
              f"{h['closed_form']:.5f} (with a free pair's effective mass: {h['free_pair']:.5f}); "
              f"saltpipe {h['saltpipe']:.5f}; "
              + ", ".join(f"LAMMPS t_c/{n} {v:.5f}" for n, v in h["lammps"].items())
              + f"; |LAMMPS - e_n| {abs(h['lammps'][max(steps)] - h['closed_form']):.1e}, allowed "
              f"{h['allowed']:.1e}: {'pass' if h['passed'] else 'FAIL'}"]
    lw = result["lammps_wall_time"]
    lines += ["", f"wall time of the same {result['shots_per_angle']} x {len(result['angles'])} "
              f"shots: saltpipe {np.sum(result['saltpipe_wall_time']):.3f} s at t_c/{conf}, "
              f"{np.sum(result['saltpipe_check_wall_time']):.3f} s at t_c/{nc}; "
              + ", ".join(f"LAMMPS {np.sum(lw[:, j]):.2f} s at t_c/{n} "
                          f"({int(np.sum(result['lammps_steps'][:, j]))} steps)"
                          for j, n in enumerate(steps))]
    lines.append("shots left out (no crossing of the level): saltpipe "
                 + ", ".join(f"{a:g} deg {u}" for a, u in zip(result["angles"],
                                                              result["shots_uncrossed_saltpipe"]))
                 + "; LAMMPS " + ", ".join(
                     f"{a:g} deg {'/'.join(str(u) for u in row)}"
                     for a, row in zip(result["angles"], result["shots_uncrossed_lammps"])))
    failed = int(np.size(result["passed"]) - np.sum(result["passed"]))
    lines.append("verdict: " + ("every row passes" if passed(result) else
                               f"{failed} row(s) fail" + ("" if h["passed"] else
                                                          ", the head-on check fails")))
    return "\n".join(lines)


# --- command line -------------------------------------------------------------------------
def settings(configfile=None) -> dict:
    """The config sections the cross-check uses: from a config file (validated), or the
    schema's defaults."""
    from ..config import load_config, section_defaults

    config = load_config(configfile) if configfile else section_defaults()
    return {k: config[k] for k in ("contact", "bed", "impact_shots", "verification")}


def run_from_settings(section: dict, lmp: str | None = None, progress=None) -> dict:
    """cross_check with the settings of a config: contact, bed, impact_shots (speed,
    seed, n_c, clearance, incoming spin) and verification (angles, shots per angle,
    saltpipe's n_c)."""
    from ..config import bed_options, contact_law, shot_options
    from ..dem.bed import bed_from

    shots, ver = section["impact_shots"], section["verification"]
    return cross_check(bed_from(bed_options(section)), contact_law(section), shot_options(section),
                       float(shots["speed"]), [float(a) for a in ver["angles"]],
                       int(ver["shots_per_angle"]), int(shots["seed"]), lmp=lmp,
                       saltpipe_steps_per_contact=int(ver["saltpipe_steps_per_contact"]),
                       incoming_spin=float(shots.get("incoming_spin", 0.0)), progress=progress)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m saltpipe.verification.lammps",
        description="Cross-check saltpipe's impact shots against LAMMPS (gran/hooke) on the "
                    "same shots; exit status 1 if a row fails, 2 if LAMMPS is missing.")
    parser.add_argument("--configfile", help="a saltpipe config (contact, bed, impact_shots, "
                        "verification); default: the schema's defaults")
    parser.add_argument("--shots", type=int, help="shots per angle (verification.shots_per_angle)")
    parser.add_argument("--angles", type=float, nargs="+", help="impact angles [degree]")
    parser.add_argument("--lmp", help="LAMMPS executable (default: $SALTPIPE_LMP or lmp)")
    parser.add_argument("--output", help="also write the result as netCDF here")
    args = parser.parse_args(argv)
    section = settings(args.configfile)
    if args.shots is not None:
        section["verification"]["shots_per_angle"] = args.shots
    if args.angles:
        section["verification"]["angles"] = args.angles
    try:
        start = time.perf_counter()
        result = run_from_settings(section, args.lmp, lambda done, total, angle: print(
            f"angle {angle:g} deg done ({done}/{total}, {time.perf_counter() - start:.1f} s)",
            file=sys.stderr, flush=True))
    except LammpsNotFound as err:
        print(f"saltpipe: {err}", file=sys.stderr)
        return 2
    print(format_table(result))
    if args.output:
        from .. import io

        io.write_netcdf(io.lammps_verification_dataset(result, section), args.output)
    return 0 if passed(result) else 1


if __name__ == "__main__":
    sys.exit(main())
