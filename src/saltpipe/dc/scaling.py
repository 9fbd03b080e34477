"""Numerics that follow the run (dc.scaling = auto) and the overlap-scaled contact law
(dc.k_n_scaling = overlap), from the case's stable periodic trajectory (PT).

The paper's DC settings suit its main case (St = 100, Sh = 0.05): flights of about 20 time
units, jumps up to about 100 d, impact speeds up to about 150. A new (St, Sh) can have
flights ten times longer, jumps of thousands of d and impacts at hundreds: a window of
2000 time units then holds a few flights, the fluid grid is too low, and Table 1's soft
spring, whose contact carries a grazing particle a tenth of d at speed 100, carries it
several d at speed 900. The stable numerical PT member nearest the
run's M says in advance how long, how high and how fast the case's jumps are:

- auto: with f = max(1, t_f / t_f,main), max_time, transient_min and steady_window are
  multiplied by f and rounded up to multiples of block_time (max_time at least its
  configured value); grid_height becomes max(grid_height, 3 H), at most MAX_GRID_HEIGHT;
  stall_step_budget is multiplied by max(1, v / REFERENCE_IMPACT_SPEED); the averaging
  window itself extends in the run until it holds dc.audit.min_flights mean flight times
  (dc.run). A case without a stable member keeps its settings as written.
- overlap: k_n is multiplied by k = max(1, (v / v_main)^2), gamma_n and gamma_t by sqrt(k),
  so that the normal restitution (which depends on gamma_n / sqrt(k_n m)) and the
  tangential damping's share are kept and the expected overlap, of order v sqrt(m / k_n),
  stays at the main case's; the contact time step t_c / n_c follows k_n.

t_f, H and v (the impact speed) are those of the case's member, t_f,main and v_main those
of the main case's stable member nearest the same M. This module does no I/O: the stage
reads the members from the PT files (io.stable_member_nearest).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

from ..params import ContactLaw, DCOptions

#: the schema's bound of dc.grid_height [d]
MAX_GRID_HEIGHT = 1.0e5
#: the grid must hold this many times the PT's jump height
GRID_HEIGHTS = 3.0
#: the impact speed at which the configured step budget is meant (about the paper's main
#: case's largest, at M -> 0: 148)
REFERENCE_IMPACT_SPEED = 150.0


@dataclass(frozen=True)
class Member:
    """What the scaling reads of one stable PT member: flight time, jump height, impact
    speed, and its hold-up."""

    flight_time: float
    jump_height: float
    impact_speed: float
    hold_up: float


def _ceil_to(value: float, step: float) -> float:
    return math.ceil(value / step - 1e-9) * step


def scaled_options(opts: DCOptions, member: Member | None, main: Member | None
                   ) -> tuple[DCOptions, list[str]]:
    """The run's options with dc.scaling = auto applied (module docstring), and one line
    per change (or why none was made); opts as given with dc.scaling = fixed."""
    if opts.scaling != "auto":
        return opts, []
    if member is None or main is None:
        which = "the case" if member is None else "the main case"
        return opts, [f"dc.scaling = auto: {which} has no stable numerical PT member: the "
                      "settings are kept as written"]
    factor = max(1.0, member.flight_time / main.flight_time)
    block = opts.block_time
    changes = {
        "max_time": max(opts.max_time, _ceil_to(opts.max_time * factor, block)),
        "transient_min": max(opts.transient_min, _ceil_to(opts.transient_min * factor, block)),
        "steady_window": max(opts.steady_window, _ceil_to(opts.steady_window * factor, block)),
        "grid_height": min(MAX_GRID_HEIGHT, max(opts.grid_height, GRID_HEIGHTS * member.jump_height)),
        "stall_step_budget": opts.stall_step_budget * max(1.0, member.impact_speed
                                                          / REFERENCE_IMPACT_SPEED),
    }
    scaled = replace(opts, **changes)
    lines = [f"dc.scaling = auto (PT member at M = {member.hold_up:.3g}: t_f = "
             f"{member.flight_time:.4g}, H = {member.jump_height:.4g}, |xi-| = "
             f"{member.impact_speed:.4g}; main case's t_f = {main.flight_time:.4g}): "
             + ", ".join(f"{k} {getattr(opts, k):g} -> {v:g}" for k, v in changes.items()
                         if v != getattr(opts, k))
             or "dc.scaling = auto: every setting kept"]
    if GRID_HEIGHTS * member.jump_height > MAX_GRID_HEIGHT:
        lines.append(f"dc.scaling = auto: 3 H = {GRID_HEIGHTS * member.jump_height:.4g} exceeds "
                     f"the largest grid, {MAX_GRID_HEIGHT:g} d: the grid is capped there")
    return scaled, lines


def scaled_contact(contact: ContactLaw, k_n_scaling: str, member: Member | None,
                   main: Member | None) -> tuple[ContactLaw, list[str]]:
    """The run's contact law with dc.k_n_scaling = overlap applied (module docstring), and
    a line saying what it did; contact as given with none."""
    if k_n_scaling != "overlap":
        return contact, []
    if member is None or main is None:
        which = "the case" if member is None else "the main case"
        return contact, [f"dc.k_n_scaling = overlap: {which} has no stable numerical PT "
                         "member: Table 1's contact law is kept"]
    factor = max(1.0, (member.impact_speed / main.impact_speed) ** 2)
    root = math.sqrt(factor)
    scaled = replace(contact, k_n=contact.k_n * factor, gamma_n=contact.gamma_n * root,
                     gamma_t=contact.gamma_t * root)
    return scaled, [f"dc.k_n_scaling = overlap: |xi-| = {member.impact_speed:.4g} against the "
                    f"main case's {main.impact_speed:.4g}: k_n x {factor:.4g} = {scaled.k_n:.4g}, "
                    f"gamma_n = {scaled.gamma_n:.4g}, gamma_t = {scaled.gamma_t:.4g}"]
