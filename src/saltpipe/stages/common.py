"""What several stages share: the saltpipe logger, the beds and the rebound law the stages
build from their sections, the impact shots' calibrated range, and a progress log."""
from __future__ import annotations

import time

from .. import io
from ..config import ConfigError, bed_options, paper_rebound_law
from ..dem.bed import bed_from
from ..logs import log


def pt_rebound_law(config: dict, law_path=None):
    """The rebound law the PT stages use: rebound.paper when rebound.source is 'paper',
    else the fit stored in law_path (results/rebound/law.nc)."""
    if config["rebound"]["source"] == "paper":
        return paper_rebound_law(config)
    if law_path is None:
        raise ConfigError("rebound.source = 'fitted' needs the fitted law (results/rebound/law.nc)")
    return io.rebound_law_from_dataset(io.read_pipeline_file(law_path, "rebound_law"))


def bed(config: dict, **changes):
    """The bed of a config's bed section (with changes)."""
    return bed_from(bed_options(config, **changes))


def dc_bed(section: dict):
    """The bed under the DC runs of a section with "dc" and "bed": the bed section's, its
    variant replaced by dc.bed_variant unless that is inherit. Only the DC runs take the
    override: the impact shots, and so the fitted rebound law, keep the bed section's."""
    variant = section["dc"].get("bed_variant", "inherit")
    return bed(section) if variant == "inherit" else bed(section, variant=variant)


def law_range(section: dict) -> dict:
    """The range over which the impact shots calibrated the rebound law: their angles
    (impact_shots.angles) and speeds (impact_shots.speed and impact_shots_sensitivity.
    speeds), {"angles": (lo, hi), "speeds": (lo, hi)}, from a section holding both."""
    angles = [float(a) for a in section["impact_shots"]["angles"]]
    speeds = [float(section["impact_shots"]["speed"]),
              *(float(v) for v in section["impact_shots_sensitivity"]["speeds"])]
    return {"angles": (min(angles), max(angles)), "speeds": (min(speeds), max(speeds))}


def progress_log(what: str, every: float = 5.0):
    """A progress(done, total) callback that logs done/total and the time left (from the
    mean time per item so far) at most every `every` seconds, and at the end."""
    start = time.perf_counter()
    last = [start]

    def progress(done, total):
        now = time.perf_counter()
        if now - last[0] >= every or done == total:
            last[0] = now
            left = (now - start) / done * (total - done)
            log.info("%s: %d/%d done, %.0f s so far, ~%.0f s left", what, done, total,
                     now - start, left)
    return progress
