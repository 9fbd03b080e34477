"""Running the same shots in LAMMPS and in saltpipe, and where each crosses the level."""
from __future__ import annotations

import math
import os
import re
import subprocess
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ...dem.bed import Bed
from ...dem.bounce import STATUS_OK, shoot_many
from ...dem.shots import SHOT_RADIUS, time_step
from ...params import ContactLaw, ShotOptions
from .common import MAX_TIME, SHOT_MASS, LammpsFailed, find_lammps
from .files import write_data, write_input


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
