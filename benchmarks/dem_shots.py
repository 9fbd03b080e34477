"""Benchmark of the DEM impact shots: contact-steps per second in the kernel, shots per
second, and the wall time of the full figure-2 campaign (one core; medians of repeats).

    python benchmarks/dem_shots.py [--repeats 5]

Targets (issue 3): >= 5e6 contact-steps/s per core in the kernel; the whole figure-2
campaign of the full config (15 angles x 2000 shots, plus the speed sweep) under 60 s on
2 cores.
"""
from __future__ import annotations

import argparse
import statistics
import time

from saltpipe.config import contact_law, load_config, shot_options
from saltpipe.stages import bed
from saltpipe.dem.bed import surface_height
from saltpipe.dem.bounce import shoot
from saltpipe.dem.contact import contact_time
from saltpipe.dem.shots import campaign, compile_kernels, speed_sweep


def median_time(fun, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        result = fun()
        times.append(time.perf_counter() - start)
    return result, statistics.median(times)


def main(repeats: int) -> None:
    config = load_config("config/config.yaml")
    law, opts, the_bed = contact_law(config), shot_options(config), bed(config)
    dt = contact_time(law.k_n, law.gamma_n, 1.0) / opts.steps_per_contact
    # kernel: a sphere resting on the bed does nothing but contact steps, on top of one
    # bed sphere (one touching pair, balanced) or in a gap between two (two pairs)
    gap_x = 0.5 * (the_bed.x[5] + the_bed.x[6])
    for label, x in (("one touching pair", float(the_bed.x[5])), ("two touching pairs", gap_x)):
        y = float(surface_height(the_bed, x, 0.5)) + 1e-9
        steps = 1_000_000
        run = lambda: shoot(x, y, 0.0, -1e-4, 0.0, 0.5, the_bed.x, the_bed.y,  # noqa: E731
                            the_bed.radius, the_bed.period, law.kernel_array(), dt, steps)
        run()  # compile
        out, wall = median_time(run, repeats)
        print(f"kernel, {label}: {out[4]} contact steps in {wall:.3f} s: "
              f"{out[4] / wall:.3g} contact-steps/s (median of {repeats})")

    shots = config["impact_shots"]
    angles, count = shots["angles"], int(shots["shots_per_angle"])
    compile_kernels()   # (numba: compiled or loaded from its cache before any timer)
    sets, wall = median_time(lambda: campaign(the_bed, law, opts, float(shots["speed"]), angles,
                                              count, int(shots["seed"])), repeats)
    n = sum(s.status.size for s in sets)
    contact_steps = sum(int(s.steps.sum()) for s in sets)
    print(f"figure-2 campaign: {len(angles)} angles x {count} shots = {n} shots in {wall:.2f} s: "
          f"{n / wall:.0f} shots/s ({1e6 * wall / n:.1f} us per shot, aiming included), "
          f"{contact_steps / wall:.3g} contact-steps/s overall "
          f"({contact_steps / n:.0f} contact steps per shot)")
    sens = config["impact_shots_sensitivity"]
    _, wall_sweep = median_time(lambda: speed_sweep(the_bed, law, opts, sens["speeds"], sens["angles"],
                                                    int(sens["shots_per_angle"]), 1), 1)
    print(f"speed sweep: {len(sens['speeds'])} speeds x {len(sens['angles'])} angles x "
          f"{sens['shots_per_angle']} shots in {wall_sweep:.2f} s")
    print(f"campaign + sweep on one core: {wall + wall_sweep:.2f} s")


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    main(parser.parse_args().repeats)
