"""The rigid bumpy bed: a periodic row of immobile spheres in close contact along x.

The spheres rest on the plane y = 0 (centre heights y_j = r_j) and each touches its
neighbours: consecutive centres are 2 sqrt(r_i r_j) apart horizontally, so that the
distance between centres is r_i + r_j. The row closes on itself over the period.
Variants: regular (all diameters 1) and random (diameters uniform in
[1 - polydispersity, 1 + polydispersity], seeded).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Bed:
    """x, y, radius: centre positions and radii of the bed spheres (sorted in x, shape
    (n,)); period: the length of the periodic row; top: the highest point of the bed."""

    x: np.ndarray
    y: np.ndarray
    radius: np.ndarray
    period: float
    variant: str

    @property
    def top(self) -> float:
        return float(np.max(self.y + self.radius))


def make_bed(variant: str = "regular", count: int = 256, polydispersity: float = 0.1,
             seed: int = 1) -> Bed:
    """A closed periodic row of `count` touching spheres."""
    if count < 3:
        raise ValueError(f"bed count = {count!r}: at least 3 spheres are needed")
    if not 0 <= polydispersity < 1:
        raise ValueError(f"bed polydispersity = {polydispersity!r}: must lie in [0, 1) "
                         "(diameters uniform in [1 - p, 1 + p])")
    if variant == "regular":
        diameter = np.ones(count)
    elif variant == "random":
        rng = np.random.default_rng(seed)
        diameter = rng.uniform(1.0 - polydispersity, 1.0 + polydispersity, count)
    else:
        raise ValueError(f"bed variant = {variant!r}: allowed are 'regular', 'random'")
    radius = 0.5 * diameter
    gaps = 2.0 * np.sqrt(radius * np.roll(radius, -1))  # from sphere j to j + 1 (cyclic)
    x = np.concatenate([[0.0], np.cumsum(gaps[:-1])])
    return Bed(x=x, y=radius.copy(), radius=radius, period=float(np.sum(gaps)), variant=variant)


def surface_height(bed: Bed, x, radius: float):
    """Height of the centre of a sphere of the given radius resting on the bed at
    abscissa x: max_j y_j + sqrt((r + r_j)^2 - (x - x_j)^2)."""
    x = np.asarray(x, dtype=float) % bed.period
    shifts = np.array([-bed.period, 0.0, bed.period])
    cx = (bed.x[None, :] + shifts[:, None]).ravel()
    cy = np.tile(bed.y, 3)
    reach = np.tile(bed.radius, 3) + radius
    dx = x[..., None] - cx
    with np.errstate(invalid="ignore"):
        h = cy + np.sqrt(reach**2 - dx**2)
    return np.nanmax(np.where(np.abs(dx) < reach, h, np.nan), axis=-1)


def bed_from(options) -> Bed:
    """The bed of a params.BedOptions."""
    return make_bed(options.variant, int(options.count), float(options.polydispersity),
                    int(options.seed))
