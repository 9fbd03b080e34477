"""One DC run: set-up, time loop in chunks, steady state, averages, checkpoints.

A run proceeds in chunks of block_time (a whole number of fluid intervals). After each
chunk the driver (this module) decides:
- steady state: once t >= transient_min, the mean flux over the last steady_window and over
  the window before it differ by less than steady_tolerance (relative) or by less than
  twice their combined standard error (from ten sub-blocks of each window): the paper's
  "flux averaged over a window is stationary". Averaging (recording) starts at the next chunk and lasts
  averaging_time. A run that is not steady by max_time - averaging_time averages anyway,
  with status not_steady.
- deposition: particles frozen at rest on the bed (kernel.py) for more than
  deposition_fraction of the hold-up on average over the averaging window.
- after every chunk, the caller's callback (the DC stage writes its checkpoints there,
  every checkpoint_interval: io.checkpoint); a run started from a checkpoint's State ends
  bit-identical to an uninterrupted one (every chunk is a pure function of the state at
  its start). This module does no file I/O.

The domain is periodic in x with length domain_length and width 1; as particles interact
only through the horizontally averaged fluid (no particle-particle contacts; with
dc.collisions = binary also by contact, collisions.py), the length enters through the
particle count N (hold-up M = sum of particle volumes / bed area) and the size of the
ensemble, while the bed row keeps its own period (bed.count spheres).
"""
from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field

import numpy as np

from ..dem.bed import Bed, make_bed
from ..dem.contact import time_step
from ..dem.bounce import FLUID_TORQUE_CODES
from .. import params
from ..params import ContactLaw, DCError, DCOptions, Flow  # noqa: F401 (DCError: part of this API)
from ..timing import Timer
from . import collisions, kernel
from .results import (CONVERGED_STATUSES, STATUS_CONVERGED, STATUS_FAILED,  # noqa: F401
                      STATUS_FLAGS, STATUS_INVALID, STATUS_NOT_STEADY, STATUS_RUNAWAY,
                      STATUS_WARNED, DCResult, results)
from .statistics import JUMP_MEANS, arrival_spin_ratio, small_angle_statistics  # noqa: F401

log = logging.getLogger("saltpipe.dc")

def particle_count(hold_up: float, opts: DCOptions) -> int:
    """N whose expected volume per bed area is the target M (params.particle_count; the
    validation's count: a run's own is particle_diameters')."""
    return params.particle_count(hold_up, opts.domain_length, opts.polydispersity)


def particle_diameters(hold_up: float, opts: DCOptions, seed: int) -> np.ndarray:
    """The diameters of a run's particles: the seed's draws, uniform in [1 - p, 1 + p], in
    the order drawn, and as many of them, N >= 1, as make the realised hold-up
    sum(pi d^3 / 6) / domain_length nearest the target M (of two equally near, the
    fewer). DCError if that N does not fit in the initial row (domain_length /
    initial_spacing particles)."""
    p = opts.polydispersity
    room = int(opts.domain_length // opts.initial_spacing)
    # (the first k draws of a size-m draw are the size-k draw: one draw serves every N)
    draws = max(room + 1, particle_count(hold_up, opts) + 1)
    diameter = np.random.default_rng(seed).uniform(1 - p, 1 + p, draws) if p > 0 else np.ones(draws)
    realised = np.cumsum(math.pi / 6 * diameter**3) / opts.domain_length
    n = int(np.argmin(np.abs(realised - hold_up))) + 1
    if n > room:
        raise DCError(f"hold-up {hold_up:g}: {n} particles do not fit in one row "
                      f"dc.initial_spacing = {opts.initial_spacing:g} apart along "
                      f"dc.domain_length = {opts.domain_length:g}")
    return diameter[:n]


@dataclass
class State:
    """Everything the kernel advances; the checkpoint holds exactly this."""

    t: float
    pos: np.ndarray
    vel: np.ndarray
    spin: np.ndarray
    radius: np.ndarray
    volume: np.ndarray
    phase: np.ndarray
    active: np.ndarray
    n_active: np.ndarray
    book: np.ndarray
    flags: np.ndarray
    U: np.ndarray
    S: np.ndarray
    moments: np.ndarray
    profile_sums: np.ndarray
    acc: np.ndarray
    jumps: np.ndarray
    n_jumps: np.ndarray
    bounces: np.ndarray
    n_bounces: np.ndarray
    counters: np.ndarray
    series: np.ndarray                # (intervals so far, kernel.N_SERIES)
    blocks: np.ndarray                # per-chunk deltas of acc while recording (n, N_ACC)
    collision_log: np.ndarray         # (rows, collisions.N_LOG): every located collision
    n_collisions: np.ndarray          # (1,) rows of collision_log used
    collision_counters: np.ndarray    # (collisions.N_CC,)
    collision_partner: np.ndarray     # (n,) the partner of a contact cut at t, or -1
    audit: np.ndarray                 # (kernel.N_AUDIT,): overlaps, highest particle, 1st stall
    recording: bool = False
    t_record: float = -1.0
    status: int = STATUS_CONVERGED
    wall_time: float = 0.0
    extra: dict = field(default_factory=dict)


def initial_state(hold_up: float, flow: Flow, opts: DCOptions, bed: Bed, seed: int) -> State:
    """The paper's start: a row of particles at rest, their bottoms initial_height above
    the bed top, initial_spacing apart; diameters drawn from the seed, as many as make
    the hold-up nearest the target (particle_diameters)."""
    diameter = particle_diameters(hold_up, opts, seed)
    n = diameter.size
    radius = 0.5 * diameter
    pos = np.empty((n, 2))
    pos[:, 0] = (np.arange(n) + 0.5) * opts.initial_spacing
    pos[:, 1] = bed.top + opts.initial_height + radius
    n_bins = int(math.ceil(opts.grid_height / opts.bin_height))
    z = np.arange(n_bins + 1) * opts.bin_height
    flags = np.zeros((n, kernel.N_FLAGS), dtype=np.int64)
    flags[:, kernel.F_PAST_APEX] = 1      # falling from rest: the first touch opens a bounce
    cap = max(1024, 64 * n)
    return State(
        t=0.0, pos=pos, vel=np.zeros((n, 2)), spin=np.zeros(n), radius=radius,
        volume=math.pi / 6 * diameter**3, phase=np.zeros(n, dtype=np.int64),
        active=np.zeros((n, 8), dtype=np.int64), n_active=np.zeros(n, dtype=np.int64),
        book=np.zeros((n, kernel.N_BOOK)), flags=flags, U=flow.St * flow.Sh * z,
        S=np.full(n_bins + 1, flow.Sh),
        moments=np.zeros((4, n_bins)), profile_sums=np.zeros((4, n_bins)),
        acc=np.zeros(kernel.N_ACC), jumps=np.zeros((cap, kernel.N_JUMP)),
        n_jumps=np.zeros(1, dtype=np.int64), bounces=np.zeros((cap, kernel.N_BOUNCE)),
        n_bounces=np.zeros(1, dtype=np.int64), counters=np.zeros(kernel.N_COUNTERS, dtype=np.int64),
        series=np.zeros((0, kernel.N_SERIES)), blocks=np.zeros((0, kernel.N_ACC + 1)),
        collision_log=np.zeros((cap if opts.collisions != "none" else 0, collisions.N_LOG)),
        n_collisions=np.zeros(1, dtype=np.int64),
        collision_counters=np.zeros(collisions.N_CC, dtype=np.int64),
        collision_partner=np.full(n, -1, dtype=np.int64), audit=np.zeros(kernel.N_AUDIT))


STATE_ARRAYS = ("pos", "vel", "spin", "radius", "volume", "phase", "active", "n_active", "book",
           "flags", "U", "S", "moments", "profile_sums", "acc", "jumps", "n_jumps", "bounces",
           "n_bounces", "counters", "series", "blocks", "collision_log", "n_collisions",
           "collision_counters", "collision_partner", "audit")


#: the scalars of a State that a checkpoint stores beside STATE_ARRAYS
STATE_SCALARS = ("t", "recording", "t_record", "status", "wall_time")


def state_arrays(state: "State") -> dict:
    """Everything a State holds, as named numpy values (what a checkpoint stores)."""
    return {"t": state.t, "recording": state.recording, "t_record": state.t_record,
            "status": state.status, "wall_time": state.wall_time,
            **{name: getattr(state, name) for name in STATE_ARRAYS}}


def state_from_arrays(data) -> "State":
    """The State of state_arrays' values (a mapping, e.g. an opened npz); ValueError if
    they do not make one (a scalar that is not one, particles counted differently)."""
    for name in STATE_SCALARS:
        if np.ndim(data[name]) != 0:
            raise ValueError(f"{name} has shape {np.shape(data[name])}, not a scalar")
    n = np.shape(data["pos"])[0]
    for name in ("pos", "vel", "spin", "radius", "volume", "phase", "active", "n_active",
                 "book", "flags", "collision_partner"):
        if np.ndim(data[name]) < 1 or np.shape(data[name])[0] != n:
            raise ValueError(f"{name} has shape {np.shape(data[name])}: not one row per "
                             f"particle ({n})")
    if not np.isfinite(float(data["t"])):
        raise ValueError(f"t = {float(data['t'])} is not finite")
    # (the kernel indexes these by its column tables: a checkpoint of another build's
    # layout would be read out of bounds)
    for name, size in (("book", kernel.N_BOOK), ("flags", kernel.N_FLAGS),
                       ("bounces", kernel.N_BOUNCE), ("jumps", kernel.N_JUMP),
                       ("counters", kernel.N_COUNTERS), ("audit", kernel.N_AUDIT),
                       ("acc", kernel.N_ACC), ("collision_log", collisions.N_LOG),
                       ("collision_counters", collisions.N_CC)):
        if np.shape(data[name])[-1] != size:
            raise ValueError(f"{name} has shape {np.shape(data[name])}: not the {size} "
                             "columns of this build (a checkpoint of another version)")
    return State(t=float(data["t"]), recording=bool(data["recording"]),
                 t_record=float(data["t_record"]), status=int(data["status"]),
                 wall_time=float(data["wall_time"]),
                 **{name: np.array(data[name]) for name in STATE_ARRAYS})


def _steady(flux: np.ndarray, t: float, opts: DCOptions) -> bool:
    """The stationarity test of the module docstring on the flux samples (one per fluid
    interval): the last two windows' means, each with its standard error from ten
    sub-blocks."""
    n = int(round(opts.steady_window / opts.fluid_interval))
    if t < opts.transient_min or flux.size < 2 * n or n < 10:
        return False
    last, before = flux[-n:], flux[-2 * n:-n]
    sub = n // 10
    means = [w[: 10 * sub].reshape(10, sub).mean(axis=1) for w in (last, before)]
    diff = abs(last.mean() - before.mean())
    se = math.sqrt(sum(m.var(ddof=1) / 10 for m in means))
    scale = max(abs(last.mean()), abs(before.mean()))
    return diff <= opts.steady_tolerance * scale or diff <= 2.0 * se


def runaway(state: State, opts: DCOptions, bed: Bed) -> float:
    """The height above the fluid origin of the highest particle if a particle is, or was
    at a fluid update (kernel.C_ABOVE_GRID), above the fluid grid (dc.grid_height); else 0.
    Above the grid U is the linear extension St Sh z of the undisturbed flow, which grows
    without bound: a particle launched there (with dc.collisions = binary, by a collision
    at a relative speed of hundreds at the top of the saltation layer) is accelerated
    further and launches others; once one is above the grid the fluid solve diverges
    within a few fluid intervals (U ~ 1e8 and more) and every particle stalls
    (docs/numerics.md). Stalled particles count: they keep the position they stalled at."""
    z0 = bed.top if opts.fluid_origin == "top" else float(np.mean(bed.y))
    z = state.pos[:, 1] - z0
    top = float(np.nanmax(z)) if np.any(np.isfinite(z)) else math.inf
    if state.counters[kernel.C_ABOVE_GRID] > 0 or top > opts.grid_height:
        return top
    return 0.0


def _grow(state: State) -> None:
    for name, count in (("jumps", "n_jumps"), ("bounces", "n_bounces"),
                        ("collision_log", "n_collisions")):
        buf = getattr(state, name)
        if getattr(state, count)[0] > buf.shape[0] // 2:
            bigger = np.zeros((2 * buf.shape[0], buf.shape[1]))
            bigger[:buf.shape[0]] = buf
            setattr(state, name, bigger)


def _moving_average_weight(opts: DCOptions) -> float:
    """Weight of the newest moments in the moving average fed to the fluid: 1 (none) for
    fluid_averaging_time = 0, else 1 - exp(-fluid_interval / fluid_averaging_time)."""
    if opts.fluid_averaging_time == 0:
        return 1.0
    return 1.0 - math.exp(-opts.fluid_interval / opts.fluid_averaging_time)


def advance_state(state: State, n_intervals: int, flow: Flow, opts: DCOptions, bed: Bed,
                  contact: ContactLaw) -> None:
    """Advance state by n_intervals fluid intervals (one kernel call), appending the time
    series and, while recording, the block sums; wall_time accumulates."""
    mode = kernel.UNIFORM if opts.mode == "uniform" else kernel.MULTIRATE
    dt = time_step(contact.k_n, contact.gamma_n, opts.steps_per_contact)
    z0 = bed.top if opts.fluid_origin == "top" else float(np.mean(bed.y))
    series = np.zeros((n_intervals, kernel.N_SERIES))
    acc_before = state.acc.copy()
    k0 = int(round(state.t / opts.fluid_interval))
    # (left out with collisions none: the kernel compiles without the collision branch;
    # the collision kernel takes the fluid solve as an argument, the collision-free one
    # only when it is sparse: one kernel of its own, compiled on first use)
    sparse = opts.fluid_solve == "sparse"
    extra, solve = (), {"fluid_skip_empty": True} if sparse else {}
    if opts.collisions != "none":
        extra = (kernel.PairState(state.collision_log, state.n_collisions,
                                  state.collision_counters, state.collision_partner,
                                  opts.collisions == "binary"),)
        solve = {"fluid_skip_empty": sparse}
    particles = kernel.Particles(state.pos, state.vel, state.spin, state.radius, state.volume,
                                 state.phase, state.active, state.n_active, state.book,
                                 state.flags)
    bed_row = kernel.BedRow(bed.x, bed.y, bed.radius, bed.period,
                            float(np.max(bed.y + bed.radius)))
    fluid_state = kernel.FluidState(state.U, state.S, state.moments, state.profile_sums,
                                    flow.drag, float(flow.St), float(flow.Sh),
                                    float(z0), float(opts.bin_height), float(opts.domain_length),
                                    _moving_average_weight(opts), float(opts.bed_layer))
    records = kernel.Records(series, state.acc, state.jumps, state.n_jumps, state.bounces,
                             state.n_bounces, state.audit)
    controls = kernel.Controls(
        mode, opts.coupling == "two_way", float(opts.fluid_interval), contact.kernel_array(), dt,
        int(min(opts.max_contact_steps, 10 * opts.fluid_interval / dt + 1000)),
        float(opts.flight_step), float(opts.freeze_speed) if mode == kernel.MULTIRATE else 0.0,
        int(opts.stall_max_cycles), float(opts.stall_step_budget), state.recording)
    with Timer() as timer:
        state.t = kernel.advance(n_intervals, k0, particles, bed_row, fluid_state, records,
                                 state.counters, controls, *extra, **solve,
                                 fluid_torque=FLUID_TORQUE_CODES[opts.fluid_torque])
    state.wall_time += timer.seconds
    # (a binary run that ran away ends its call early: kernel.advance)
    done = int(round(state.t / opts.fluid_interval)) - k0
    state.series = np.concatenate([state.series, series[:done]])
    if state.recording and n_intervals > 0:   # (the compiling warm-up adds no block)
        delta = np.concatenate([[state.t], state.acc - acc_before])
        state.blocks = np.concatenate([state.blocks, delta[None, :]])
    _grow(state)


def compile_kernels() -> None:
    """Compile the DC kernel (or load it from numba's cache): one advance of no interval
    of a tiny system, with the argument types of every run (the compile_kernels rule runs
    it once, before the DC runs, so that they load it rather than each compile it)."""
    _compile(DCOptions(domain_length=16.0, grid_height=10.0))


def compile_collision_kernels() -> None:
    """Compile the DC kernel with collisions between particles (dc.collisions = binary; or
    load it from numba's cache), as compile_kernels: only a build with collisions needs it."""
    _compile(DCOptions(domain_length=16.0, grid_height=10.0, collisions="binary"))


def compile_sparse_kernels() -> None:
    """Compile the collision-free DC kernel with dc.fluid_solve = sparse (or load it from
    numba's cache), as compile_kernels: only a build with such runs needs it (the collision
    kernel takes the fluid solve as an argument)."""
    _compile(DCOptions(domain_length=16.0, grid_height=10.0, fluid_solve="sparse"))


def _compile(opts: DCOptions) -> None:
    tiny = make_bed("regular", 8)
    flow = Flow(100.0, 0.05)
    state = initial_state(1e-2, flow, opts, tiny, 0)
    advance_state(state, 0, flow, opts, tiny, ContactLaw())


def simulate(St: float, Sh: float, hold_up: float, opts: DCOptions, bed: Bed,
             contact: ContactLaw, seed: int, state: State | None = None,
             on_chunk=None) -> DCResult:
    """Run one DC simulation to the end of its averaging window; returns its results
    (see results()). It starts from `state` (e.g. a checkpoint's) or afresh, and calls
    on_chunk(state) after every chunk (the caller's checkpoints, or an interruption by an
    exception): this function does no file I/O."""
    flow = Flow(float(St), float(Sh))   # (ValueError naming St or Sh if either is not fit)
    if not (isinstance(hold_up, (int, float)) and math.isfinite(hold_up) and 0 < hold_up <= 1):
        raise DCError(f"hold_up = {hold_up!r}: must be a number in (0, 1]")
    opts.check()
    dt = time_step(contact.k_n, contact.gamma_n, opts.steps_per_contact)
    area = float(opts.domain_length) * 1.0
    per_chunk = int(round(opts.block_time / opts.fluid_interval))
    if state is None:
        state = initial_state(hold_up, flow, opts, bed, seed)
    # compile the kernel first (an advance of no interval changes nothing), so that
    # wall_time measures the simulation, not numba's compiler
    wall = state.wall_time
    advance_state(state, 0, flow, opts, bed, contact)
    state.wall_time = wall
    last_progress = state.t
    while True:
        if state.status == STATUS_RUNAWAY:     # (a checkpoint of a run that ran away: done)
            break
        if (state.recording and state.t >= state.t_record + opts.averaging_time - 1e-9
                and not _window_too_short(state, opts)):
            break
        advance_state(state, per_chunk, flow, opts, bed, contact)
        height = runaway(state, opts, bed)
        if height > 0.0:
            state.status = STATUS_RUNAWAY
            log.error("M = %g: a particle at %.0f d above the fluid origin, above the fluid "
                      "grid (dc.grid_height = %g) at t = %g: the run has run away (no steady "
                      "state; see docs/numerics.md) and is ended, flagged runaway", hold_up,
                      height, opts.grid_height, state.t)
            if on_chunk is not None:
                on_chunk(state)
            break
        if not state.recording:
            steady = _steady(state.series[:, kernel.S_FLUX], state.t, opts)
            late = state.t >= opts.max_time - opts.averaging_time - 1e-9
            if steady or late:
                state.recording = True
                state.t_record = state.t
                state.status = STATUS_CONVERGED if steady else STATUS_NOT_STEADY
                state.n_jumps[0] = 0
                state.n_bounces[0] = 0
                log.info("M = %g: %s at t = %g, averaging over %g", hold_up,
                         "steady" if steady else "NOT steady (max_time reached)", state.t,
                         opts.averaging_time)
        if state.t - last_progress >= opts.progress_interval - 1e-9:
            last_progress = state.t
            rate = state.wall_time / max(state.t, 1e-9)
            end = (state.t_record + opts.averaging_time if state.recording
                   else max(opts.transient_min + 2 * opts.steady_window, state.t) + opts.averaging_time)
            log.info("M = %g: t = %g, flux = %.4g, moving hold-up = %.4g, ~%.0f s left",
                     hold_up, state.t, state.series[-per_chunk:, kernel.S_FLUX].mean(),
                     state.series[-1, kernel.S_MOVING], rate * max(end - state.t, 0.0))
        if on_chunk is not None:
            on_chunk(state)
    return results(state, flow, hold_up, opts, seed, dt, area, contact)


def _window_too_short(state: State, opts: DCOptions) -> bool:
    """With dc.scaling = auto: whether the averaging window, at its configured length or
    more, still holds fewer than dc.audit.min_flights mean flight times of its jumps so far
    and may grow by another chunk within max_time."""
    if opts.scaling != "auto" or state.t + opts.block_time > opts.max_time + 1e-9:
        return False
    flights = state.jumps[:state.n_jumps[0], kernel.J_TF]
    window = state.t - state.t_record
    return flights.size == 0 or window / flights.mean() < opts.audit.min_flights
