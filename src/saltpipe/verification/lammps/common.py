"""The cross-check's constants, errors, and finding LAMMPS."""
from __future__ import annotations

import os
import re
import shutil
import subprocess


from ...dem.bed import Bed
from ...dem.contact import time_step as contact_step
from ...dem.shots import SHOT_RADIUS
from ...params import ContactLaw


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
