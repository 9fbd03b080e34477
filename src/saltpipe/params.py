"""Frozen parameter sets shared by the solvers.

All quantities are dimensionless (paper §2): lengths in d, velocities in sqrt(g' d),
times in sqrt(d / g'), with g' = g (rho_p - rho_f) / rho_p the reduced gravity.
Solvers take these dataclasses, never config dictionaries or paths.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace
from importlib import resources

import yaml

#: yaml's safe loader, in C where libyaml is there (5-10 times faster than the pure-Python one)
SAFE_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)

with resources.files("saltpipe").joinpath("schema.yaml").open() as _fh:
    _SCHEMA_SECTIONS = yaml.load(_fh, Loader=SAFE_LOADER)["properties"]


def _schema_defaults(section: str) -> dict:
    """The defaults of one section of the config schema (saltpipe/schema.yaml): the one
    place where every option's default is written."""
    props = _SCHEMA_SECTIONS[section]["properties"]
    # (a number the schema writes as 5120 is a float where the schema says "number")
    return {k: float(v["default"]) if v.get("type") == "number" else v["default"]
            for k, v in props.items() if "default" in v}


def schema_enum(section: str, key: str) -> tuple[str, ...]:
    """The values the config schema allows for a choice (its enum): the one place they are
    written."""
    return tuple(_SCHEMA_SECTIONS[section]["properties"][key]["enum"])


def schema_maximum(section: str, key: str) -> float:
    """The config schema's maximum for section.key (its upper bound: the one place it is
    written)."""
    return float(_SCHEMA_SECTIONS[section]["properties"][key]["maximum"])


def schema_problem(section: str, key: str, value) -> str | None:
    """What is wrong with `value` for section.key by the schema's enum and its sign and upper
    bounds (exclusiveMinimum 0, minimum 0, maximum, exclusiveMaximum), or None. A minimum
    above 0 (steps_per_contact >= 5, stall_max_cycles >= 100, ...) is a floor for configs,
    which tests and studies built in Python may go under on purpose: here it only says the
    value must be positive."""
    prop = _SCHEMA_SECTIONS[section]["properties"][key]
    where = f"{section}.{key} = {value!r}"
    if "enum" in prop:
        return None if value in prop["enum"] else f"{where}: allowed values: " + ", ".join(prop["enum"])
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    lo, hi = prop.get("minimum"), prop.get("maximum")
    if (prop.get("exclusiveMinimum") == 0 or (lo is not None and lo > 0)) and not value > 0:
        return f"{where}: must be positive"
    if lo == 0 and hi is not None and not 0 <= value <= hi:
        return f"{where}: must lie in [0, {hi:g}]"
    if lo == 0 and not value >= 0:
        return f"{where}: must be at least 0"
    if hi is not None and not value <= hi:
        return f"{where}: must be at most {hi:g}"
    if "exclusiveMaximum" in prop and not value < prop["exclusiveMaximum"]:
        return f"{where}: must be below {prop['exclusiveMaximum']:g}"
    return None


_CONTACT, _SHOTS = _schema_defaults("contact"), _schema_defaults("impact_shots")
_PT_ANALYTIC, _PT_NUMERIC = _schema_defaults("pt_analytic"), _schema_defaults("pt_numeric")
_DC, _BED = _schema_defaults("dc"), _schema_defaults("bed")
_AUDIT = {k: float(v["default"]) for k, v in _SCHEMA_SECTIONS["dc"]["properties"]["audit"]
          ["properties"].items()}
#: the fluid torque on a DC particle's spin: none (eq. 2.13) or stokes (kernel codes in dc)
FLUID_TORQUES = schema_enum("dc", "fluid_torque")
#: how the DC fluid is solved: full (the tridiagonal system over every bin up to the highest
#: particle) or sparse (its empty stretches eliminated in closed form: dc.fluid.solve_sparse)
FLUID_SOLVES = schema_enum("dc", "fluid_solve")
#: collisions between moving DC particles: none (the paper), binary (they collide) or count
#: (the paper's collision-free motion, the contacts it passes through located and counted);
#: codes in dc.collisions
COLLISIONS = schema_enum("dc", "collisions")

#: Drag coefficient times St: C_D = 18 / St (Stokes drag per unit particle mass).
STOKES_DRAG_FACTOR = 18.0


def _require_finite(owner: str, **values) -> None:
    """ValueError naming the first of values that is not a finite number."""
    for name, value in values.items():
        try:
            finite = math.isfinite(value)
        except TypeError:
            raise ValueError(f"{owner}.{name} = {value!r}: must be a number") from None
        if not finite:
            raise ValueError(f"{owner}.{name} = {value!r}: must be a finite number")


#: the largest St and Sh the solvers take (config/schema.yaml says why)
MAX_STOKES, MAX_SHIELDS = 1.0e6, 1.0e4


@dataclass(frozen=True)
class Flow:
    """The shearing flow of one case.

    St : fall Stokes number (inverse dimensionless fluid viscosity), > 0.
    Sh : Shields number, the dimensionless fluid shear stress far from the bed, > 0.
    """

    St: float
    Sh: float

    def __post_init__(self):
        _require_finite("Flow", St=self.St, Sh=self.Sh)
        for name, top in (("St", MAX_STOKES), ("Sh", MAX_SHIELDS)):
            value = getattr(self, name)
            if not 0 < value <= top:
                raise ValueError(f"Flow.{name} = {value!r}: must be a positive number, at most "
                                 f"{top:g}")

    @property
    def drag(self) -> float:
        """C_D = 18 / St, the linear drag coefficient per unit particle mass."""
        return STOKES_DRAG_FACTOR / self.St


@dataclass(frozen=True)
class ReboundLaw:
    """Mean rebound of a sphere on the rigid bumpy bed (paper eqs 2.10-2.11).

    e   = a - b sin(theta)               (ratio of rebound to impact speed)
    e_y = a_y / sqrt(sin(theta)) - b_y   (ratio of vertical velocities)

    with theta the impact angle. At theta = 90 deg both ratios coincide, so
    a - b = a_y - b_y (checked to 1e-9, relative).
    """

    a: float
    b: float
    a_y: float
    b_y: float
    source: str = "paper"

    def __post_init__(self):
        _require_finite("ReboundLaw", a=self.a, b=self.b, a_y=self.a_y, b_y=self.b_y)
        if not self.a_y > 0:
            raise ValueError(f"ReboundLaw.a_y = {self.a_y!r}: must be positive")
        gap = (self.a - self.b) - (self.a_y - self.b_y)
        if abs(gap) > 1e-9 * max(1.0, abs(self.a - self.b)):
            raise ValueError(
                f"ReboundLaw: a - b = {self.a - self.b!r} differs from a_y - b_y = "
                f"{self.a_y - self.b_y!r}; the laws must agree at theta = 90 deg"
            )


#: The coefficients fitted in the paper (§3, first paragraph), as the schema writes them
#: (rebound.paper: the one place they are typed)
PAPER_REBOUND_LAW = ReboundLaw(**{k: float(v["default"]) for k, v in _SCHEMA_SECTIONS["rebound"]
                                   ["properties"]["paper"]["properties"].items()}, source="paper")


@dataclass(frozen=True)
class AnalyticFamilyOptions:
    """Numerical options of the analytical PT family.

    members          : number of family members, both ends and the fold included.
    spacing          : "cosine" clusters members towards both ends (where M -> 0 and
                       log-scaled axes need resolution), "uniform" spaces them evenly in w.
    jacobian_fd_step : relative step of the central finite differences of the jump map.
    """

    members: int = _PT_ANALYTIC["members"]
    spacing: str = _PT_ANALYTIC["spacing"]
    jacobian_fd_step: float = _PT_ANALYTIC["jacobian_fd_step"]

    def __post_init__(self):
        if self.members < 5:
            raise ValueError(f"members = {self.members!r}: at least 5 are needed")
        if self.spacing not in ("cosine", "uniform"):
            raise ValueError(f"spacing = {self.spacing!r}: allowed are 'cosine', 'uniform'")
        if not 0 < self.jacobian_fd_step < 1e-2:
            raise ValueError(
                f"jacobian_fd_step = {self.jacobian_fd_step!r}: must lie in (0, 1e-2)"
            )


@dataclass(frozen=True)
class ContactLaw:
    """Contact model of Table 1, in units of m (mass of a unit-diameter sphere), d and g'.

    k_n: normal stiffness; gamma_n, gamma_t: normal and tangential damping; mu: friction.
    friction_bound: "positive" bounds the friction by mu max(f_n, 0) (the default: no
    friction while the dashpot pulls), "absolute" by mu |f_n| (LAMMPS's gran/hooke).
    """

    k_n: float = _CONTACT["k_n"]
    gamma_n: float = _CONTACT["gamma_n"]
    gamma_t: float = _CONTACT["gamma_t"]
    mu: float = _CONTACT["mu"]
    friction_bound: str = _CONTACT["friction_bound"]

    def __post_init__(self):
        _require_finite("ContactLaw", k_n=self.k_n, gamma_n=self.gamma_n, gamma_t=self.gamma_t,
                        mu=self.mu)
        if not self.k_n > 0:
            raise ValueError(f"ContactLaw.k_n = {self.k_n!r}: must be positive")
        for name in ("gamma_n", "gamma_t", "mu"):
            if not getattr(self, name) >= 0:
                raise ValueError(f"ContactLaw.{name} = {getattr(self, name)!r}: must be >= 0")
        if self.friction_bound not in ("positive", "absolute"):
            raise ValueError(f"ContactLaw.friction_bound = {self.friction_bound!r}: allowed "
                             f"are 'positive', 'absolute'")

    def kernel_array(self):
        """The law as the numba kernels take it (dem.contact.law_array)."""
        from .dem.contact import law_array

        return law_array(self.k_n, self.gamma_n, self.gamma_t, self.mu, self.friction_bound)


@dataclass(frozen=True)
class BedOptions:
    """The rigid bumpy bed (dem.bed.make_bed): variant "regular" (equal diameters) or
    "random" (diameters uniform within 1 +- polydispersity, seeded), count spheres."""

    variant: str = _BED["variant"]
    count: int = _BED["count"]
    polydispersity: float = _BED["polydispersity"]
    seed: int = _BED["seed"]


@dataclass(frozen=True)
class ShotOptions:
    """Numerics of the impact-shot experiment.

    steps_per_contact : n_c, the time step is dt = t_c / n_c with t_c the duration of a
                        normal contact against an immobile bed sphere.
    max_contact_steps : a shot still in contact after this many steps (a sphere trapped or
                        resting between bed spheres) ends with a status.
    clearance         : height above the bed's reach at which a shot starts [d].
    """

    steps_per_contact: int = _SHOTS["steps_per_contact"]
    max_contact_steps: int = _SHOTS["max_contact_steps"]
    clearance: float = _SHOTS["clearance"]

    def __post_init__(self):
        if self.steps_per_contact < 4:
            raise ValueError(f"steps_per_contact = {self.steps_per_contact!r}: at least 4")
        if self.max_contact_steps < 10 * self.steps_per_contact:
            raise ValueError(f"max_contact_steps = {self.max_contact_steps!r}: at least "
                             f"10 x steps_per_contact")


@dataclass(frozen=True)
class NumericOptions:
    """Numerics of the numerical PT.

    members           : family members between the two M = 0 ends (the fold is added).
    tolerance         : solve_bvp tolerance (relative residual of the collocation).
    initial_nodes     : nodes of the initial sigma mesh (refined by the solver).
    max_nodes         : largest mesh solve_bvp may build.
    concentration_cap : c_max of the smooth cap of c inside 1/(1 - c).
    cap_alternative   : second c_max, to report the sensitivity of M and Q to the cap.
    shooting_rtol     : relative tolerance of the shooting integrator (DOP853).
    jacobian_fd_step  : relative step of the central differences of re-solves (the
                        Jacobian of a shot member; the check of an implicit one).
    step_check_every  : check the stability Jacobian on every n-th member.
    """

    members: int = _PT_NUMERIC["members"]
    tolerance: float = _PT_NUMERIC["tolerance"]
    step_check_every: int = _PT_NUMERIC["step_check_every"]
    cap_check_every: int = _PT_NUMERIC["cap_check_every"]
    initial_nodes: int = _PT_NUMERIC["initial_nodes"]
    max_nodes: int = _PT_NUMERIC["max_nodes"]
    concentration_cap: float = _PT_NUMERIC["concentration_cap"]
    cap_alternative: float = _PT_NUMERIC["cap_alternative"]
    shooting_rtol: float = _PT_NUMERIC["shooting_rtol"]
    jacobian_fd_step: float = _PT_NUMERIC["jacobian_fd_step"]


def mean_particle_volume(polydispersity: float) -> float:
    """(pi/6) E[d^3] of DC diameters uniform in [1 - p, 1 + p]: E[d^3] = ((1 + p)^4 -
    (1 - p)^4) / (8 p) (1 at p = 0)."""
    p = polydispersity
    mean_d3 = ((1 + p) ** 4 - (1 - p) ** 4) / (8 * p) if p > 0 else 1.0
    return math.pi / 6 * mean_d3


def particle_count(hold_up: float, domain_length: float, polydispersity: float) -> int:
    """The number of DC particles N whose expected volume per bed area (width 1) is the
    hold-up M, diameters uniform in [1 - p, 1 + p] (mean_particle_volume)."""
    return max(1, int(round(hold_up * domain_length / mean_particle_volume(polydispersity))))


#: float64 words the DC State holds (dc.run.initial_state) per particle (pos, vel, spin,
#: radius, volume, phase, active[8], n_active, book, flags, collision_partner), per record
#: row (a jump, a bounce; a located collision), per fluid bin (U, S, moments[4],
#: profile_sums[4] and the tridiagonal solve's lower, diag, upper, rhs and solution) and per
#: time-series row (the series' columns, a block's accumulators); tests/test_config_checks.py
#: checks them against dc.layout
DC_WORDS = {"particle": 2 + 2 + 1 + 1 + 1 + 1 + 8 + 1 + 17 + 3 + 1, "record": 12 + 10,
            "collision": 7, "bin": 2 + 4 + 4 + 5, "series": 5, "block": 6 + 1}


def dc_memory_terms(n_particles: int, opts: "DCOptions") -> dict[str, float]:
    """The bytes of dc_memory_bytes by what they grow with: "particles" (the particles and
    their record rows), "bins" (the fluid grid), "series" (the time series) and "blocks"
    (the block averages), in that order."""
    w = DC_WORDS
    n = int(n_particles)
    rows = max(1024, 64 * n)
    bins = math.ceil(opts.grid_height / opts.bin_height)
    collision = w["collision"] if opts.collisions != "none" else 0
    return {"particles": 8.0 * (w["particle"] * n + rows * (w["record"] + collision)),
            "bins": 8.0 * w["bin"] * bins,
            "series": 8.0 * w["series"] * opts.max_time / opts.fluid_interval,
            "blocks": 8.0 * w["block"] * opts.max_time / opts.block_time}


def dc_memory_bytes(n_particles: int, opts: "DCOptions") -> float:
    """A lower bound of the memory one DC run of n_particles holds, in bytes: 8 bytes per
    float64 word of its State and its fluid solve (DC_WORDS),

        8 [w_p N + R (w_r + w_c [collisions]) + w_b B + w_s T / dt_f + w_k T / T_b],

    with R = max(1024, 64 N) the rows of the jump and bounce records (and of the collision
    log, when dc.collisions is not none), B = ceil(grid_height / bin_height) the fluid
    bins, T = max_time, dt_f = fluid_interval and T_b = block_time (the time series grows
    one row per fluid update, the block averages one per block): the sum of
    dc_memory_terms. The settings as given: dc.scaling = auto may raise grid_height (to at
    most 1e5) and max_time at run time."""
    return sum(dc_memory_terms(n_particles, opts).values())


class DCError(ValueError):
    """Settings a DC run cannot start from; the message names the key and the value."""


#: how a DC run's numerics are chosen (dc.scaling) and its contact law (dc.k_n_scaling)
DC_SCALINGS = schema_enum("dc", "scaling")
K_N_SCALINGS = schema_enum("dc", "k_n_scaling")


@dataclass(frozen=True)
class AuditBounds:
    """The bounds of a DC run's validity checks (dc.audit; dc/audit.py): the 99th
    percentile of the contacts' largest overlaps (over d) and of the bed contacts' travel
    (impact speed times t_c, over d) past which a run is warned or invalid, the mean
    flight times its averaging window must hold, the flux drift between
    the window's halves (in standard errors) and the highest particle over the fluid
    grid's height past which it is warned."""

    overlap_warn: float = _AUDIT["overlap_warn"]
    overlap_fail: float = _AUDIT["overlap_fail"]
    travel_warn: float = _AUDIT["travel_warn"]
    travel_fail: float = _AUDIT["travel_fail"]
    min_flights: float = _AUDIT["min_flights"]
    drift_sigmas: float = _AUDIT["drift_sigmas"]
    grid_fraction_warn: float = _AUDIT["grid_fraction_warn"]


@dataclass(frozen=True)
class DCOptions:
    """Settings of the DC runs (config section dc; units of d, sqrt(d/g'), sqrt(g'd))."""

    domain_length: float = _DC["domain_length"]
    polydispersity: float = _DC["polydispersity"]
    fluid_origin: str = _DC["fluid_origin"]          # "top" of the bed spheres or their "centres"
    bin_height: float = _DC["bin_height"]
    grid_height: float = _DC["grid_height"]
    fluid_interval: float = _DC["fluid_interval"]
    fluid_averaging_time: float = _DC["fluid_averaging_time"]    # 0: no time averaging
    flight_step: float = _DC["flight_step"]
    steps_per_contact: int = _DC["steps_per_contact"]
    mode: str = _DC["mode"]            # or "uniform" (the fine-step reference)
    coupling: str = _DC["coupling"]          # or "one_way": the undisturbed profile, no solve
    fluid_torque: str = _DC["fluid_torque"]         # or "stokes": spin relaxes to half the vorticity
    fluid_solve: str = _DC["fluid_solve"]           # or "sparse": empty bins in closed form
    collisions: str = _DC["collisions"]             # "binary": moving spheres collide; "count"
    freeze_speed: float = _DC["freeze_speed"]
    deposition_fraction: float = _DC["deposition_fraction"]
    family_split_height: float = _DC["family_split_height"]
    bed_layer: float = _DC["bed_layer"]
    transient_min: float = _DC["transient_min"]
    steady_window: float = _DC["steady_window"]
    steady_tolerance: float = _DC["steady_tolerance"]
    averaging_time: float = _DC["averaging_time"]
    max_time: float = _DC["max_time"]
    block_time: float = _DC["block_time"]
    checkpoint_interval: float = _DC["checkpoint_interval"]
    progress_interval: float = _DC["progress_interval"]
    initial_height: float = _DC["initial_height"]
    initial_spacing: float = _DC["initial_spacing"]
    max_contact_steps: int = _DC["max_contact_steps"]
    stall_max_cycles: int = _DC["stall_max_cycles"]
    stall_step_budget: float = _DC["stall_step_budget"]
    scaling: str = _DC["scaling"]          # or "auto": the numerics follow the run
    k_n_scaling: str = _DC["k_n_scaling"]  # or "overlap" (applied to the run's ContactLaw)
    audit: AuditBounds = AuditBounds()

    def with_knob(self, knob: str, value: float) -> "DCOptions":
        """These options with knob = value (an averaging window keeps the transient
        allowance max_time - averaging_time)."""
        opts = replace(self, **{knob: int(value) if knob == "steps_per_contact" else float(value)})
        if knob == "averaging_time":
            opts = replace(opts, max_time=self.max_time - self.averaging_time + float(value))
        return opts

    def check(self) -> None:
        for f in fields(self):      # every number finite, every length positive
            value = getattr(self, f.name)
            if isinstance(value, (int, float)) and not isinstance(value, bool):
                if not math.isfinite(value):
                    raise DCError(f"dc.{f.name} = {value!r}: must be a finite number")
        # each field's enum, sign and upper bound: the schema's (schema_problem)
        dc_schema = _SCHEMA_SECTIONS["dc"]["properties"]
        for f in fields(self):
            if f.name in dc_schema:
                problem = schema_problem("dc", f.name, getattr(self, f.name))
                if problem:
                    raise DCError(problem)
        # (below: what the schema cannot say, a field against another)
        if self.collisions != "none" and self.mode != "multirate":
            raise DCError(f"dc.collisions = {self.collisions} with dc.mode = {self.mode!r}: "
                          "collisions are searched between the closed-form flights of "
                          "dc.mode = multirate")
        if self.collisions != "none" and self.fluid_interval > self.flight_step:
            raise DCError(f"dc.collisions = {self.collisions} with dc.fluid_interval = "
                          f"{self.fluid_interval:g} > dc.flight_step = {self.flight_step:g}: "
                          "collisions are searched between flights of one step per fluid "
                          "interval, so fluid_interval must be at most flight_step")
        ratio = self.block_time / self.fluid_interval
        if abs(ratio - round(ratio)) > 1e-9 or ratio < 1:
            raise DCError(f"dc.block_time = {self.block_time:g}: must be a whole multiple of "
                          f"dc.fluid_interval = {self.fluid_interval:g}")
        for key in ("steady_window", "averaging_time", "checkpoint_interval"):
            value = getattr(self, key)
            if value < self.block_time:
                raise DCError(f"dc.{key} = {value:g}: must be at least dc.block_time = "
                              f"{self.block_time:g}")
        if self.grid_height < self.bin_height:
            raise DCError(f"dc.grid_height = {self.grid_height:g}: must be at least dc.bin_height "
                          f"= {self.bin_height:g} (the fluid grid holds at least one bin)")
        if self.initial_spacing < 1 + self.polydispersity:
            raise DCError(f"dc.initial_spacing = {self.initial_spacing:g}: must be at least the "
                          f"largest diameter, 1 + dc.polydispersity = {1 + self.polydispersity:g} "
                          "(the particles of the initial row may not overlap)")
        if self.max_time < self.averaging_time:
            raise DCError(f"dc.max_time = {self.max_time:g}: must be at least "
                          f"dc.averaging_time = {self.averaging_time:g}")
        if not self.stall_max_cycles >= 1:      # (the schema's floor, 100, is a config's)
            raise DCError(f"dc.stall_max_cycles = {self.stall_max_cycles!r}: must be positive")
        for check in ("overlap", "travel"):
            warn, fail = getattr(self.audit, f"{check}_warn"), getattr(self.audit, f"{check}_fail")
            if not warn <= fail:
                raise DCError(f"dc.audit.{check}_warn = {warn:g}: must be at most "
                              f"dc.audit.{check}_fail = {fail:g}")
