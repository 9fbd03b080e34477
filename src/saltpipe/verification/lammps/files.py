"""LAMMPS's input: the data file of the bed and the shots, and the input script."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ...dem.bed import Bed
from ...dem.shots import SHOT_RADIUS
from ...params import ContactLaw
from .common import BED_MASS, HALT_EVERY, SHOT_MASS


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
