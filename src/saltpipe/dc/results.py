"""The results of a finished DC run from its state (a dc.run.State), as one DCResult: the
averaging window's means with block errors, the momentum balance, the profiles, every jump
and bounce, the collision statistics, the validity audit (dc/audit.py) and the run's status.

Names: a DCResult's scalars, meta, audit and collisions are keyed by their netCDF variable
names; its jumps and bounces by the names of their netCDF variables after "per_jump_" and
"per_bounce_" (jumps["height"] is per_jump_height, whose window mean is the scalar
jump_height); its series has the columns layout.SERIES_COLUMNS. io/dc.py maps them one to one.
"""
from __future__ import annotations

import logging
import math
from dataclasses import asdict, dataclass
from types import MappingProxyType

import numpy as np

from ..dem.contact import contact_time
from ..params import ContactLaw, DCOptions, Flow
from . import audit, collisions, kernel
from .statistics import JUMP_MEANS, PER_JUMP
# the run statuses (dc.status: constants only, importable without the kernels)
from .status import (CONVERGED_STATUSES, STATUS_CLASSES, STATUS_CONVERGED,  # noqa: F401
                     STATUS_FAILED, STATUS_FLAGS, STATUS_INVALID, STATUS_NOT_STEADY,
                     STATUS_RUNAWAY, STATUS_WARNED)

log = logging.getLogger("saltpipe.dc")


def _block_error(values: np.ndarray) -> float:
    values = values[np.isfinite(values)]
    if values.size < 2:
        return float("nan")
    return float(values.std(ddof=1) / math.sqrt(values.size))


@dataclass(frozen=True)
class DCResult:
    """One finished DC run (module docstring for the names). flow: its Flow; scalars: the
    averaging window's means and block errors (*_err); meta: counters, times and the
    status; series: (fluid updates, layout.N_SERIES); profiles on height (bin centres);
    jumps, bounces: per-record arrays; options: the DCOptions as a dict; audit: each
    check's number and verdict, and the first stall; collisions: the collision statistics
    (dc.collisions = binary or count), else None. Its tables are read-only mappings.
    result["scalars"] reads the field of that name (the mapping access of earlier versions)."""

    flow: Flow
    scalars: MappingProxyType
    meta: MappingProxyType
    series: np.ndarray
    profiles: MappingProxyType
    height: np.ndarray
    jumps: MappingProxyType
    bounces: MappingProxyType
    options: MappingProxyType
    audit: MappingProxyType
    collisions: MappingProxyType | None = None

    def __getitem__(self, name: str):
        if name == "collisions" and self.collisions is None:
            raise KeyError(name)
        return getattr(self, name)

    def __contains__(self, name: str) -> bool:
        return name in self.__dataclass_fields__ and (name != "collisions"
                                                      or self.collisions is not None)


def jump_table(state, opts: DCOptions) -> dict:
    """Per-jump arrays of the averaging window (impact/rebound velocities, angles, H, L),
    by their netCDF names after "per_jump_"."""
    j = state.jumps[:state.n_jumps[0]]
    K = kernel
    out = {"end_time": j[:, K.J_T_END], "particle": j[:, K.J_PARTICLE].astype(np.int64),
           "rebound_vx": j[:, K.J_RVX], "rebound_vy": j[:, K.J_RVY], "rebound_spin": j[:, K.J_RW],
           "impact_vx": j[:, K.J_IVX], "impact_vy": j[:, K.J_IVY], "impact_spin": j[:, K.J_IW],
           "height": j[:, K.J_H], "length": j[:, K.J_L], "flight_time": j[:, K.J_TF],
           "diameter": 2 * j[:, K.J_R]}
    out["impact_speed"] = np.hypot(out["impact_vx"], out["impact_vy"])
    out["rebound_speed"] = np.hypot(out["rebound_vx"], out["rebound_vy"])
    out["impact_angle"] = np.degrees(np.arctan2(-out["impact_vy"], out["impact_vx"]))
    out["rebound_angle"] = np.degrees(np.arctan2(out["rebound_vy"], out["rebound_vx"]))
    out["family"] = (out["height"] >= opts.family_split_height).astype(np.int8)
    return out


def contact_travel(bounces: dict, contact: ContactLaw) -> np.ndarray:
    """|xi-| t_c / d of each bounce (bounce_table): how far the impact carries the particle
    in one normal contact time against an immobile bed sphere, t_c of its mass d^3."""
    d = np.asarray(bounces["diameter"], float)
    speed = np.hypot(bounces["impact_vx"], bounces["impact_vy"])
    times = np.array([contact_time(contact.k_n, contact.gamma_n, di**3) for di in d])
    return speed * times / d if d.size else np.zeros(0)


def run_status(status: int, checks: dict) -> int:
    """The run's status from the driver's (converged, not_steady or runaway) and its
    audit's verdicts (audit.run_audit): a stall fails the run (unless it ran away); a
    check past its failure bound makes a converged or unsteady run invalid_numerics; a
    warning makes a converged run converged_with_warnings."""
    warnings, failures = audit.verdict_counts(checks)
    if status == STATUS_RUNAWAY:
        return status
    if checks["check_stalls"] == audit.CHECK_FAIL:
        return STATUS_FAILED
    if failures:
        return STATUS_INVALID
    if status == STATUS_CONVERGED and warnings:
        return STATUS_WARNED
    return status


def collisions_per_jump(jumps: dict, log: np.ndarray) -> np.ndarray:
    """How many collisions of the log (rows of collisions.N_LOG) each jump had: those of its
    particle in (take-off, landing], take-off = end_time - flight_time."""
    times = np.concatenate([log[:, collisions.L_T], log[:, collisions.L_T]])
    who = np.concatenate([log[:, collisions.L_I], log[:, collisions.L_J]]).astype(np.int64)
    count = np.zeros(jumps["end_time"].size, dtype=np.int64)
    for p in np.unique(jumps["particle"]):
        mine = np.sort(times[who == p])
        rows = jumps["particle"] == p
        end = jumps["end_time"][rows]
        count[rows] = (np.searchsorted(mine, end, side="right")
                       - np.searchsorted(mine, end - jumps["flight_time"][rows], side="right"))
    return count


def collision_results(state, jumps: dict, n_blocks: int, block_time: float) -> dict:
    """The collision statistics of the averaging window (dc.collisions = binary or count): the
    collision rate per particle and time unit (2 per collision), with its block error, the
    fraction of jumps with a mid-air collision, and each jump's count."""
    log = state.collision_log[:state.n_collisions[0]]
    log = log[log[:, collisions.L_T] >= state.t_record - 1e-9]
    n = state.volume.size
    which = np.clip(((log[:, collisions.L_T] - state.t_record) / block_time).astype(int), 0,
                    n_blocks - 1)
    per_block = np.bincount(which, minlength=n_blocks)[:n_blocks] * 2.0 / (n * block_time)
    counts = collisions_per_jump(jumps, log)
    T = state.acc[kernel.A_TIME]
    return {"collision_rate": 2.0 * log.shape[0] / (n * T) if T > 0 else math.nan,
            "collision_rate_err": _block_error(per_block),
            "collision_jump_fraction": float((counts > 0).mean()) if counts.size else float("nan"),
            "per_jump_collisions": counts}


def bounce_table(state) -> dict:
    b = state.bounces[:state.n_bounces[0]]
    K = kernel
    return {"time": b[:, K.K_T], "particle": b[:, K.K_PARTICLE].astype(np.int64),
            "impact_vx": b[:, K.K_IVX], "impact_vy": b[:, K.K_IVY], "impact_spin": b[:, K.K_IW],
            "rebound_vx": b[:, K.K_RVX], "rebound_vy": b[:, K.K_RVY], "rebound_spin": b[:, K.K_RW],
            "diameter": 2 * b[:, K.K_R], "max_overlap": b[:, K.K_OVERLAP]}


def results(state, flow: Flow, hold_up_target, opts: DCOptions, seed, dt, area,
            contact: ContactLaw | None = None) -> DCResult:
    """The DCResult of a finished run's state (which it leaves as it is): steady averages
    with block errors, time series, profiles, jumps, run metadata, the audit (dc/audit.py:
    each check's number and verdict, and the first stall) and the contact law the run used
    (default: Table 1's)."""
    Sh = flow.Sh
    K = kernel
    T = state.acc[K.A_TIME]
    if not T > 0:      # (a run that ran away before its averaging window: no averages)
        T = math.nan
    per_chunk = int(round(opts.block_time / opts.fluid_interval))
    rec = state.series[state.series[:, kernel.S_TIME] >= state.t_record - 1e-9]
    blocks = rec[: rec.shape[0] // per_chunk * per_chunk].reshape(-1, per_chunk, K.N_SERIES).mean(axis=1)
    scalars = {
        "hold_up": float(state.volume.sum() / area), "hold_up_target": float(hold_up_target),
        "hold_up_deviation": float(state.volume.sum() / area / hold_up_target - 1.0),
        "n_particles": int(state.volume.size),
        "flux": state.acc[K.A_FLUX] / T, "flux_err": _block_error(blocks[:, K.S_FLUX]),
        "particle_stress_bed": state.acc[K.A_S0] / T, "particle_stress_bed_err": _block_error(blocks[:, K.S_STRESS]),
        "concentration_bed": float(rec[:, K.S_LOW].mean()),
        "concentration_bed_err": _block_error(blocks[:, K.S_LOW]),
        "moving_hold_up": state.acc[K.A_MOVING] / T,
    }
    scalars["fluid_stress_bed"] = Sh - scalars["particle_stress_bed"]
    scalars["fluid_stress_bed_err"] = scalars["particle_stress_bed_err"]
    # momentum balance: drag the particles receive vs momentum they give the bed, per area
    b = state.blocks
    dT = np.diff(np.concatenate([[state.t_record], b[:, 0]]))
    drag_blocks = b[:, 1 + K.A_DRAG] / area / dT
    contact_blocks = -b[:, 1 + K.A_CONTACT] / area / dT
    scalars["drag_rate"] = state.acc[K.A_DRAG] / area / T
    scalars["drag_rate_err"] = _block_error(drag_blocks)
    scalars["bed_momentum_rate"] = -state.acc[K.A_CONTACT] / area / T
    scalars["bed_momentum_rate_err"] = _block_error(contact_blocks)
    resid = blocks[:, 3][: contact_blocks.size] - contact_blocks[: blocks.shape[0]]
    scalars["momentum_balance_residual"] = scalars["particle_stress_bed"] - scalars["bed_momentum_rate"]
    scalars["momentum_balance_residual_err"] = _block_error(resid)
    jumps = jump_table(state, opts)
    # (the window's blocks: averaging_time's, or more with dc.scaling = auto)
    nb = max(1, int(round((T if math.isfinite(T) else opts.averaging_time) / opts.block_time)))
    which = np.clip(((jumps["end_time"] - state.t_record) / opts.block_time).astype(int), 0,
                    nb - 1)
    for name in JUMP_MEANS:
        v = jumps[PER_JUMP.get(name, name)]
        scalars[name] = float(v.mean()) if v.size else float("nan")
        means = np.array([v[which == k].mean() if np.any(which == k) else np.nan for k in range(nb)])
        scalars[name + "_err"] = _block_error(means)
    scalars["jump_count"] = int(jumps["end_time"].size)
    high = jumps["family"] == 1
    scalars["high_family_fraction"] = float(high.mean()) if high.size else float("nan")
    # (with nothing frozen the difference is round-off of the time sums, ~1e-14: zero)
    frozen_fraction = 1.0 - scalars["moving_hold_up"] / scalars["hold_up"]
    frozen_fraction = 0.0 if frozen_fraction < 1e-9 else frozen_fraction
    scalars["frozen_fraction"] = frozen_fraction
    scalars["deposition"] = int(frozen_fraction > opts.deposition_fraction)
    # profiles on the bins, trimmed above the highest occupied bin
    ps = state.profile_sums
    dz = opts.bin_height
    occupied = np.nonzero(ps[0] > 0)[0]
    top = min(ps.shape[1], (occupied[-1] + 1 if occupied.size else 1) + int(round(10 / dz)))
    with np.errstate(invalid="ignore", divide="ignore"):
        profiles = {"concentration": ps[0, :top] / (T * area * dz),
                    "particle_vx": np.where(ps[0, :top] > 0, ps[1, :top] / ps[0, :top], np.nan),
                    "fluid_velocity": ps[2, :top] / T, "fluid_stress": ps[3, :top] / T}
    profiles["particle_stress"] = Sh - profiles["fluid_stress"]
    c = state.counters
    bounces = bounce_table(state)
    pair_overlaps = None
    if opts.collisions == "binary":
        rows = state.collision_log[:state.n_collisions[0]]
        pair_overlaps = rows[rows[:, collisions.L_T] >= state.t_record - 1e-9, collisions.L_OVERLAP]
    contact = contact or ContactLaw()
    checks = audit.run_audit(opts.audit, bed_overlaps=bounces["max_overlap"],
                             pair_overlaps=pair_overlaps, travels=contact_travel(bounces, contact),
                             audit_record=state.audit, counters=c,
                             window_time=T, flight_times=jumps["flight_time"],
                             block_flux=blocks[:, 1], grid_height=opts.grid_height)
    status = run_status(state.status, checks)
    if c[K.C_STALLS] > 0 and status == STATUS_FAILED:
        log.error("%s: the run is flagged failed_stalled_particles",
                  audit.stall_message(state.audit, c))
    for line in audit.describe(checks, opts.audit, opts.grid_height):
        log.warning("M = %g: %s", hold_up_target, line)
    record = state.audit
    checks.update(stall_guard=int(record[K.X_STALL_GUARD]), stall_time=float(record[K.X_STALL_T]),
                  stall_impact_speed=float(record[K.X_STALL_IMPACT_SPEED]),
                  stall_overlap=float(record[K.X_STALL_OVERLAP]))
    meta = {"wall_time": state.wall_time, "seed": int(seed), "status": int(status),
            "contact_steps": int(c[K.C_CONTACT_STEPS]), "flight_steps": int(c[K.C_FLIGHT_STEPS]),
            "fine_steps": int(c[K.C_FINE_STEPS]), "touches": int(c[K.C_TOUCHES]),
            "fluid_updates": int(c[K.C_FLUID]), "dropped_records": int(c[K.C_DROPPED]),
            "freezes": int(c[K.C_FREEZE]), "releases": int(c[K.C_RELEASE]),
            "above_grid_samples": int(c[K.C_ABOVE_GRID]), "stalls": int(c[K.C_STALLS]),
            "steady_time": float(state.t_record), "end_time": float(state.t),
            "averaging_time": float(T), "contact_time_step": float(dt),
            "k_n": float(contact.k_n), "gamma_n": float(contact.gamma_n),
            "gamma_t": float(contact.gamma_t)}
    collided = None
    if opts.collisions != "none":
        collided = collision_results(state, jumps, nb, opts.block_time)
        jumps = {**jumps, "collisions": collided.pop("per_jump_collisions")}
        cc = state.collision_counters
        collided.update({name: int(cc[k]) for k, name in enumerate(COLLISION_COUNTERS)})
        collided = MappingProxyType(collided)
    frozen = MappingProxyType
    return DCResult(flow=flow, scalars=frozen(scalars), meta=frozen(meta),
                    series=state.series.copy(), profiles=frozen(profiles),
                    height=(np.arange(top) + 0.5) * dz, jumps=frozen(jumps),
                    bounces=frozen(bounces), options=frozen(asdict(opts)),
                    audit=frozen(checks), collisions=collided)


#: the run's collision counters (collisions.CC_*), by their output names
COLLISION_COUNTERS = ("collisions_located", "collisions_resumed",
                      "collision_missed_pair_intervals", "collision_steps",
                      "collision_pairs_compared", "collision_bed_handoffs",
                      "collisions_enduring_cut", "collision_searches_unresolved",
                      "collision_records_dropped")
