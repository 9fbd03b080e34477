"""The size of each job, in the physical units its cost grows with, from the config alone.

- A DC run (dc_run, study_run, threshold_run, dc_check_run): its flight steps, N T / dt
  (N = M L / V particles on a bed of length L, V the mean particle volume, as the run
  counts them: params.particle_count; T its simulated time, dt the smaller of the flight
  step and the fluid interval), and its contact steps, n_c N T / t_f (one bed
  contact per particle and flight time t_f, of n_c steps). T is not known before the run
  (it stops once its flux is steady): T = transient_min + 2 steady_window + averaging_time,
  at most max_time. t_f is the analytical PT's (the paper's rebound law, which needs no
  impact shot): the stable (high-w) member at hold-up M, the fold's beyond the fold M_max,
  and the threshold member's (w_c) for a case below the threshold.
- The DC studies run in their job's process (dc_convergence, dc_extremes): the same steps
  summed over their runs.
- The numerical PT (pt_numeric, and pt_extremes' families of 11 members): its members and their w, as sum(sqrt(w)) over `members`
  members spaced as the analytical family's (the numerical BVP's cost per member grows with
  its jump; the exponent 1/2 is a fixed shape of the model, not a fitted coefficient).
  A case below the analytical threshold has no member.
- Impact shots (impact_shots, spin_shots, shot_sensitivity, shot_convergence): shots x n_c,
  the contact steps of their campaigns.

Every other rule has no size: its cost is a constant (start-up, reading, drawing).
"""
from __future__ import annotations

from dataclasses import replace
from functools import lru_cache

from ..params import particle_count

#: the rules that run one DC simulation each (the same script, dc_run.py)
DC_RULES = ("dc_run", "study_run", "threshold_run", "dc_check_run")
#: the rules that run several DC simulations in their own process
DC_STUDY_RULES = ("dc_convergence", "dc_extremes")
#: the rules that run numerical PT families
PT_RULES = ("pt_numeric", "pt_extremes")
#: the rules that run campaigns of impact shots
SHOT_RULES = ("impact_shots", "spin_shots", "shot_sensitivity", "shot_convergence")
#: the sizes' units, for the table of coefficients (per million of each)
FEATURES = {
    "dc": ("flight steps", "contact steps"),
    "dc_study": ("flight steps", "contact steps"),
    "pt_numeric": ("sum of sqrt(w) over the members",),
    "shots": ("shot contact steps",),
}


def group_of(rule: str) -> str:
    """The cost group of a rule: "dc", "dc_study", "pt_numeric", "shots", or the rule
    itself (a constant)."""
    if rule in DC_RULES:
        return "dc"
    if rule in DC_STUDY_RULES:
        return "dc_study"
    if rule in PT_RULES:
        return "pt_numeric"
    if rule in SHOT_RULES:
        return "shots"
    return rule


class Sizer:
    """The sizes of a config's jobs; the analytical PT of each case is solved once."""

    def __init__(self, config: dict):
        self.config = config
        self.fold_cases: set[str] = set()

    # --- the analytical PT, once per case -------------------------------------------------
    def family(self, St: float, Sh: float, members: int | None = None):
        """The analytical PT family of (St, Sh) with the paper's law (members: its count)."""
        return _family(float(St), float(Sh), members, _law_key(self.config),
                       self.config["pt_analytic"]["spacing"])

    def fold_hold_up(self, St: float, Sh: float) -> float | None:
        """The analytical PT's fold M_max, None below the threshold."""
        fam = self.family(St, Sh)
        return fam.scalars["fold_hold_up"] if fam.members else None

    def flight_time(self, St: float, Sh: float, hold_up: float) -> float:
        """t_f of the analytical PT at hold-up M (module docstring)."""
        import numpy as np

        fam = self.family(St, Sh)
        if not fam.members:
            from ..pt.analytic import trajectory_solution

            w_c = fam.scalars["critical_rebound_vy"]
            sol = trajectory_solution(np.array([w_c]), float(St), _paper_law(_law_key(self.config)))
            return float(np.asarray(sol["flight_time"]).ravel()[0])
        w = fam.members["rebound_vy"]
        stable = w >= fam.scalars["fold_rebound_vy"]       # the high-w branch
        m, tf = fam.members["hold_up"][stable], fam.members["flight_time"][stable]
        if hold_up >= fam.scalars["fold_hold_up"]:
            return float(tf[np.argmax(m)])
        order = np.argsort(m)
        return float(np.interp(hold_up, m[order], tf[order]))

    # --- sizes ---------------------------------------------------------------------------
    def dc(self, case: dict, hold_up: float, dc: dict) -> tuple[float, float]:
        """(flight steps, contact steps) of one DC run (module docstring)."""
        particles = particle_count(hold_up, dc["domain_length"], dc.get("polydispersity", 0.0))
        time = min(dc["max_time"],
                   dc["transient_min"] + 2 * dc["steady_window"] + dc["averaging_time"])
        step = min(dc["flight_step"], dc["fluid_interval"])
        t_f = self.flight_time(case["St"], case["Sh"], hold_up)
        work = particles * time
        return work / step, dc["steps_per_contact"] * work / max(t_f, 1e-3)

    def pt_numeric(self, case_name: str) -> float:
        """sum(sqrt(w)) over the numerical PT's members (module docstring)."""
        import numpy as np

        from ..config import case as config_case

        c = config_case(self.config, case_name)
        return self.pt_family(c.flow.St, c.flow.Sh, int(c.config["pt_numeric"]["members"]))

    def pt_family(self, St: float, Sh: float, members: int) -> float:
        """sum(sqrt(w)) over `members` members of the family of (St, Sh) (0 below the
        threshold)."""
        import numpy as np

        fam = self.family(St, Sh, members)
        if not fam.members:
            return 0.0
        return float(np.sum(np.sqrt(fam.members["rebound_vy"])))

    def pt_extremes(self) -> float:
        """sum(sqrt(w)) over the pt_extremes families: 11 members at each St and factor of
        Sh_c (the near-threshold one included), as saltpipe.pt.numeric_studies runs them."""
        from ..pt.analytic import critical_shields

        ext = self.config["pt_extremes"]
        law = _paper_law(_law_key(self.config))
        total = 0.0
        for St in ext["St"]:
            threshold = critical_shields(float(St), law).critical_shields
            for factor in (ext["near_threshold"], *ext["shields_factors"]):
                total += self.pt_family(float(St), float(factor) * threshold, 11)
        return total

    def dc_study(self, rule: str, wildcards: dict) -> tuple[float, float]:
        """(flight steps, contact steps) of all the runs of a dc_convergence knob or of
        dc_extremes (saltpipe.dc.convergence.knob_study, stages.dc_extremes)."""
        from ..config import dc_study_settings

        c = self.config
        runs = []
        if rule == "dc_convergence":
            study, base = c["dc_convergence"], dc_study_settings(c)
            case = c["figures"]["main_case"]
            values = study["knobs"][wildcards["knob"]]
            if wildcards["knob"] == "seeds":
                runs = [(case, study["hold_up"], base)] * int(max(values))
            else:
                runs = [(case, study["hold_up"], {**base, wildcards["knob"]: v})
                        for v in values for _ in range(int(study["seeds"]))]
        elif rule == "dc_extremes":
            ext = c["dc_extremes"]
            base = {**c["dc"], **{k: ext[k] for k in ("domain_length", "averaging_time",
                                                      "max_time")}}
            runs = [(r, r["hold_up"], base) for r in ext["runs"]]
        else:
            raise ValueError(f"rule {rule!r}: not a DC study ({', '.join(DC_STUDY_RULES)})")
        steps = [self.dc(case, hold_up, dc) for case, hold_up, dc in runs]
        return sum(s[0] for s in steps), sum(s[1] for s in steps)

    def shots(self, rule: str) -> float:
        """Contact steps of a shot rule's campaigns, shots x n_c (SHOT_RULES)."""
        c = self.config
        n_c = c["impact_shots"]["steps_per_contact"]
        if rule == "impact_shots":
            s = c["impact_shots"]
            return len(s["angles"]) * s["shots_per_angle"] * n_c
        if rule == "spin_shots":        # with the DC's arrival spin and without it
            s = c["spin_shots"]
            return 2 * len(s["angles"]) * s["shots_per_angle"] * n_c
        if rule == "shot_sensitivity":  # the speed scan and two scenario variants
            s = c["impact_shots_sensitivity"]
            return (len(s["speeds"]) + 2) * len(s["angles"]) * s["shots_per_angle"] * n_c
        if rule == "shot_convergence":  # each n_c, then independent campaigns of N shots
            s = c["shot_convergence"]
            angles = len(s["angles"])
            by_steps = sum(s["steps_per_contact"]) + s["reference_steps_per_contact"]
            return angles * (s["shots"] * by_steps
                             + s["repeats"] * sum(s["shots_per_angle"]) * n_c)
        raise ValueError(f"rule {rule!r}: not a shot rule ({', '.join(SHOT_RULES)})")

    def dc_section(self, rule: str, wildcards: dict) -> dict:
        """The params section of a DC run's job (its case, hold-up, dc settings)."""
        from .. import targets

        w = wildcards
        if rule == "dc_run":
            return targets.dc_run_config(self.config, w["case"], w["value"])
        if rule == "study_run":
            return targets.switch_run_config(self.config, w["study"], w["case"], w["value"])
        if rule == "threshold_run":
            return targets.threshold_run_config(self.config, w["value"], w["replicate"])
        if rule == "dc_check_run":
            return targets.dc_check_config(self.config, w["case"], w["value"], w["variant"])
        raise ValueError(f"rule {rule!r}: not a DC run rule ({', '.join(DC_RULES)})")

    def size(self, rule: str, wildcards: dict) -> tuple[float, ...]:
        """The job's size (FEATURES of its group; () for a constant rule), in millions."""
        group = group_of(rule)
        if group == "dc":
            section = self.dc_section(rule, wildcards)
            steps = self.dc(section["case"], section["hold_up"], section["dc"])
            return tuple(s / 1e6 for s in steps)
        if group == "dc_study":
            return tuple(s / 1e6 for s in self.dc_study(rule, wildcards))
        if group == "pt_numeric":
            size = (self.pt_numeric(wildcards["case"]) if rule == "pt_numeric"
                    else self.pt_extremes())
            return (size / 1e6,)
        if group == "shots":
            return (self.shots(rule) / 1e6,)
        return ()


def _law_key(config: dict) -> tuple:
    p = config["rebound"]["paper"]
    return tuple(float(p[k]) for k in ("a", "b", "a_y", "b_y"))


def _paper_law(key: tuple):
    from ..params import ReboundLaw

    return ReboundLaw(*key, source="paper")


@lru_cache(maxsize=None)
def _family(St: float, Sh: float, members, law_key: tuple, spacing: str):
    from ..params import AnalyticFamilyOptions, Flow
    from ..pt.analytic import analytic_family

    options = AnalyticFamilyOptions(spacing=spacing)
    if members is not None:
        options = replace(options, members=max(int(members), 5))
    return analytic_family(Flow(St=St, Sh=Sh), _paper_law(law_key), options)
