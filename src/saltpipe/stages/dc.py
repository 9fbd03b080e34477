"""The stages of the DC simulations (workflow/rules/dc.smk): one run (dc_run, through the
checkpointed driver simulate_with_checkpoints, with its settings resolved from the PT by
dc_run_settings), a case's grid from its PT fold (dc_grid) and its runs as one dataset
(dc_case)."""
from __future__ import annotations

import functools
import os
from contextlib import nullcontext
from dataclasses import replace
from pathlib import Path

from .. import io
from ..config import ConfigError, case_name, contact_law, dc_options, run_seed
from .common import dc_bed, law_range, log


class Interrupted(RuntimeError):
    """Raised by simulate_with_checkpoints(interrupt_after=k) after k chunks (tests of
    resuming)."""


def simulate_with_checkpoints(St: float, Sh: float, hold_up: float, opts, the_bed, contact,
                              seed: int, checkpoint=None, key: str = "",
                              interrupt_after: int | None = None, finish=None) -> dict:
    """dc.run.simulate with the stage's checkpoints: resumes from `checkpoint` if it holds
    a state made with the same settings (key), writes one every dc.checkpoint_interval of
    simulated time, and removes it when the run is done; with a checkpoint it holds the
    run's lock (io.run_lock: a second process on the same run raises io.RunLocked).

    finish(result): what the run leaves (a RunOutput: its file finish.output), done
    holding the lock, after the final state is checkpointed and before the checkpoint is
    removed: a failed or killed write loses no simulation (the rerun resumes from the
    final state and only writes). With a checkpoint, the temporary files a killed process
    of this run left (io.remove_stale_temporaries: of the checkpoint and of finish.output)
    are removed under the lock first.
    interrupt_after: stop (raise Interrupted) after that many chunks, checkpoint written
    (tests)."""
    from ..dc.run import simulate

    with io.run_lock(checkpoint) if checkpoint is not None else nullcontext():
        if checkpoint is not None:
            outputs = [finish.output] if finish is not None else []
            io.remove_stale_temporaries(checkpoint, *outputs)
        state = io.load_checkpoint(checkpoint, key) if checkpoint is not None else None
        if state is not None:
            log.info("resuming from %s at t = %g", checkpoint, state.t)
        done = {"chunks": 0, "last": state.t if state is not None else 0.0, "state": state}

        def on_chunk(st):
            done["chunks"] += 1
            done["state"] = st
            if checkpoint is not None and st.t - done["last"] >= opts.checkpoint_interval - 1e-9:
                done["last"] = st.t
                io.save_checkpoint(st, checkpoint, key)
            if interrupt_after is not None and done["chunks"] >= interrupt_after:
                if checkpoint is not None:
                    io.save_checkpoint(st, checkpoint, key)
                raise Interrupted(f"interrupted at t = {st.t:g}")

        result = simulate(St, Sh, hold_up, opts, the_bed, contact, seed, state=state,
                          on_chunk=on_chunk)
        if finish is not None:
            final = done["state"]
            if checkpoint is not None and final is not None and final.t != done["last"]:
                io.save_checkpoint(final, checkpoint, key)     # (the simulation is safe)
            finish(result)
        if checkpoint is not None:
            Path(checkpoint).unlink(missing_ok=True)
        return result


class RunOutput:
    """The finish of a DC run (simulate_with_checkpoints): its file written from the
    result (write(result) -> Dataset), and `output`, whose stale temporaries a rerun
    removes."""

    def __init__(self, output, write, checkpoint=None):
        self.output, self.write, self.checkpoint = Path(output), write, checkpoint

    def __call__(self, result) -> None:
        try:
            io.write_netcdf(self.write(result), self.output, kind="dc_run")
        except io.OutputWriteError as err:
            if self.checkpoint is None:
                raise
            raise io.OutputWriteError(
                f"{err} (the finished simulation is kept in {self.checkpoint}: the rerun "
                "writes it without simulating again)") from err


#: what a DC run reads of a numerical PT family: its stable members (dc.scaling.Member) and
#: its threshold
PT_BRIEF = ("stable", "hold_up", "flight_time", "jump_height", "impact_speed", "critical_shields")


@functools.lru_cache(maxsize=8)
def _pt_brief(path: str, stamp: tuple):
    """PT_BRIEF of a numerical PT family file, read once per process and file version
    (stamp: its mtime and size; a process running several DC runs reads the main case's
    family once)."""
    return io.read_pipeline_file(path, "pt_numeric", variables=PT_BRIEF)


def pt_brief(path):
    """PT_BRIEF of the numerical PT family file `path` (None: None), read once per process
    while the file stays as it is."""
    if path is None:
        return None
    if not os.path.exists(path):
        return io.read_pipeline_file(path, "pt_numeric")      # (PipelineFileError: no file)
    info = os.stat(path)
    return _pt_brief(str(Path(path).resolve()), (info.st_mtime_ns, info.st_size))


def _pt_member(path, hold_up: float):
    """dc.scaling.Member of the stable numerical PT member nearest hold_up in the family
    file `path` (None: no file, or no stable member)."""
    from ..dc.scaling import Member

    if path is None:
        return None
    found = io.stable_member_nearest(pt_brief(path), hold_up)
    return None if found is None else Member(**found)


def dc_run_settings(section: dict, numeric_path=None, main_numeric_path=None):
    """The options, contact law and seed of one DC run (dc_run's section), with
    dc.scaling = auto and dc.k_n_scaling = overlap resolved from the stable numerical PT
    members nearest its M of its case (numeric_path) and of the main case
    (main_numeric_path), and a dc_check variant (section["check"]) applied; and the lines
    that say what was resolved."""
    from ..dc.scaling import MAX_GRID_HEIGHT, scaled_contact, scaled_options
    from ..grids import DC_CHECK_VARIANTS

    St, Sh = float(section["case"]["St"]), float(section["case"]["Sh"])
    opts = dc_options(section["dc"])
    M = float(section["hold_up"])
    member, main = _pt_member(numeric_path, M), _pt_member(main_numeric_path, M)
    opts, lines = scaled_options(opts, member, main)
    contact, more = scaled_contact(contact_law(section), opts.k_n_scaling, member, main)
    lines += more
    check = section.get("check")
    replicate = int(section.get("replicate", 0))
    if check == "seed":
        replicate = 1
    elif check == "steps_per_contact":
        opts = replace(opts, steps_per_contact=2 * opts.steps_per_contact)
    elif check == "grid_height":
        opts = replace(opts, grid_height=min(MAX_GRID_HEIGHT, 2.0 * opts.grid_height))
    elif check is not None:
        raise ValueError(f"dc_check variant {check!r}: one of {', '.join(DC_CHECK_VARIANTS)}")
    if check is not None:
        lines.append(f"dc_check variant {check}: the grid run with "
                     + {"seed": "a second seed (replicate 1)",
                        "steps_per_contact": f"n_c = {opts.steps_per_contact}",
                        "grid_height": f"grid_height = {opts.grid_height:g}"}[check])
    seed = run_seed(int(section["dc"]["seed"]), case_name(St, Sh), M, replicate)
    return opts, contact, seed, lines


def grid_warning(St: float, Sh: float, grid_height: float) -> str | None:
    """A warning when the fluid grid, dc.grid_height, is below twice the case's highest
    analytical PT jump (the family's M = 0 end on its high-w branch, with the paper's law,
    rebound.paper's defaults: a few ms), or None (also below the threshold): above the
    grid U is the undisturbed flow's linear extension, and a jump that reaches it runs
    away."""
    from ..config import paper_rebound_law, section_defaults
    from ..params import Flow
    from ..pt.analytic import analytic_solution, critical_shields, family_ends

    flow, law = Flow(St=St, Sh=Sh), paper_rebound_law(section_defaults())
    threshold = critical_shields(St, law)
    ends = family_ends(flow, law, threshold.rebound_vy) if Sh > threshold.critical_shields else None
    if ends is None:
        return None
    highest = float(analytic_solution(ends[1], flow, law)["jump_height"])
    if grid_height >= 2 * highest:
        return None
    return (f"dc.grid_height = {grid_height:g} is below twice the highest jump of the analytical "
            f"PT of St = {St:g}, Sh = {Sh:g} ({highest:.4g} d at M -> 0, the paper's law): jumps "
            "may leave the fluid grid (a run whose particles do is flagged runaway); raise "
            "dc.grid_height, or set dc.scaling = auto")


def dc_run(section: dict, output, checkpoint=None, numeric_path=None,
           main_numeric_path=None) -> int:
    """One DC run: section = {"case": entry, "hold_up": M, "dc": resolved settings,
    "contact", "bed"}, and optionally "replicate": r (a study's repeated runs, default 0)
    and "check": a dc_check variant (DC_CHECK_VARIANTS); its seed is config.run_seed of
    dc.seed, the case, M and r (r = 0: the grid run's seed). With dc.scaling = auto or
    dc.k_n_scaling = overlap its numerics or contact law follow the stable numerical PT of
    its case (numeric_path) and of the main case (main_numeric_path): dc_run_settings.
    Resumes from `checkpoint` if one made with the same section and resolved settings
    exists. Returns the run's status."""
    from dataclasses import asdict

    from ..dc.run import STATUS_FLAGS
    from ..params import Flow

    St, Sh = float(section["case"]["St"]), float(section["case"]["Sh"])
    name, flow = case_name(St, Sh), Flow(St=St, Sh=Sh)
    M = float(section["hold_up"])
    opts, contact, seed, lines = dc_run_settings(section, numeric_path, main_numeric_path)
    for line in lines:
        log.info("%s M = %g: %s", name, M, line)
    warning = grid_warning(St, Sh, opts.grid_height)
    if warning:
        log.warning("%s M = %g: %s", name, M, warning)
    threshold = None
    if numeric_path is not None:
        threshold = {"critical_shields": float(pt_brief(numeric_path)["critical_shields"])}
    the_bed = dc_bed(section)
    # (the particle-count rule is in the key: a checkpoint made under the earlier rule, the
    # floor of the target's count, is not resumed with another number of particles)
    key = io.section_hash({**section, "resolved": {"dc": asdict(opts), "contact": asdict(contact),
                                                   "seed": seed,
                                                   "particle_count": "nearest realised M"}})
    finish = RunOutput(output, lambda result: io.dc_run_dataset(result, section, the_bed.variant,
                                                                threshold), checkpoint)
    result = simulate_with_checkpoints(St, Sh, M, opts, the_bed, contact, seed,
                                       checkpoint=checkpoint, key=key, finish=finish)
    s, m = result.scalars, result.meta
    log.info("%s M = %g (%d particles): %s, Q = %.4g +- %.2g, H = %.3g, L = %.4g, theta = %.3g deg, "
             "|xi-| = %.4g, momentum residual %.2g +- %.2g, deposition %d, %.1f s", name, M,
             s["n_particles"], STATUS_FLAGS[m["status"]], s["flux"], s["flux_err"], s["jump_height"],
             s["jump_length"], s["impact_angle"], s["impact_speed"], s["momentum_balance_residual"],
             s["momentum_balance_residual_err"], s["deposition"], m["wall_time"])
    return m["status"]


def dc_grid(section: dict, numeric_path, output) -> list[float]:
    """The DC grid of a case given as fractions of its numerical PT's fold M_max
    (section = {"case": name, "hold_ups": {fold_fractions, [from, to, count]}, "dc":
    resolved settings}; grids.fold_grid), written as JSON {"hold_ups", "fold_hold_up",
    "source"} to output. ConfigError naming the case and its Sh_c when it has no fold and
    no range to fall back on, or when its particles would not fit the domain."""
    import json

    from ..config import fit_problems
    from ..grids import fold_grid

    numeric = io.read_pipeline_file(numeric_path, "pt_numeric")
    fold = float(numeric["fold_hold_up"]) if "fold_hold_up" in numeric else float("nan")
    spec, name = section["hold_ups"], section["case"]
    try:
        grid = fold_grid(spec, fold)
    except ValueError:
        sh_c = float(numeric["critical_shields"]) if "critical_shields" in numeric else float("nan")
        raise ConfigError(f"{name}: dc.hold_ups = {spec!r}: the case has no fold (its numerical PT: "
                          f"{numeric.attrs.get('status_message', 'no family')}; Sh_c = {sh_c:.4g}) "
                          "and no from/to/count to fall back on") from None
    problems = fit_problems(name, {"dc": {"hold_ups": grid}}, section["dc"], grid)
    if problems:
        raise ConfigError("; ".join(problems))
    source = "fold" if fold > 0 else "range"
    log.info("%s: DC grid %s (%s)", name, ", ".join(f"{m:g}" for m in grid),
             f"fractions of M_max = {fold:.4g}" if source == "fold" else
             "no fold: the range beside the fractions")
    io.write_text_atomic(output, json.dumps({"hold_ups": grid, "fold_hold_up": fold,
                                             "source": source}, indent=1) + "\n")
    return grid


def dc_case(section: dict, run_paths, output, numeric_path=None, check_paths=None) -> None:
    """One case's DC runs over its M grid (results/dc/<case>.nc), with the case's transport
    thresholds from its numerical PT file (below_threshold, Sh over the numerical and the
    analytical Sh_c of the law it used), each run's share of impacts in the rebound law's
    calibrated range (law_range, when the section holds impact_shots and
    impact_shots_sensitivity) and the case's convergence check (check_paths: {variant: run
    file}, dc_check)."""
    runs = [io.read_pipeline_file(p, "dc_run") for p in run_paths]
    threshold = None
    if numeric_path is not None:
        numeric = io.read_pipeline_file(numeric_path, "pt_numeric")
        threshold = {"critical_shields": float(numeric["critical_shields"])}
        if "analytic_critical_shields" in numeric:
            threshold["analytic_critical_shields"] = float(numeric["analytic_critical_shields"])
    calibrated = law_range(section) if "impact_shots" in section else None
    checks = {v: io.read_pipeline_file(p, "dc_run") for v, p in (check_paths or {}).items()}
    ds = io.dc_case_dataset(runs, section, threshold, calibrated, checks or None)
    if "below_threshold" in ds and int(ds["below_threshold"]) == 1:
        log.warning("%s: Sh is at or below the numerical PT's transport threshold (Sh / Sh_c = "
                    "%.3g): no periodic trajectory exists, and the DC runs' transport is a "
                    "result of their own", section.get("case", ""), float(ds["shields_over_critical"]))
    io.write_netcdf(ds, output, kind="dc_case")
