"""The cross-check's command line (python -m saltpipe.verification.lammps)."""
from __future__ import annotations

import argparse
import sys
import time


from .common import LammpsNotFound
from .compare import cross_check, format_table, passed


def settings(configfile=None) -> dict:
    """The config sections the cross-check uses: from a config file (validated), or the
    schema's defaults."""
    from ...config import load_config, section_defaults

    config = load_config(configfile) if configfile else section_defaults()
    return {k: config[k] for k in ("contact", "bed", "impact_shots", "verification")}


def run_from_settings(section: dict, lmp: str | None = None, progress=None) -> dict:
    """cross_check with the settings of a config: contact, bed, impact_shots (speed,
    seed, n_c, clearance, incoming spin) and verification (angles, shots per angle,
    saltpipe's n_c)."""
    from ...config import bed_options, contact_law, shot_options
    from ...dem.bed import bed_from

    shots, ver = section["impact_shots"], section["verification"]
    return cross_check(bed_from(bed_options(section)), contact_law(section), shot_options(section),
                       float(shots["speed"]), [float(a) for a in ver["angles"]],
                       int(ver["shots_per_angle"]), int(shots["seed"]), lmp=lmp,
                       saltpipe_steps_per_contact=int(ver["saltpipe_steps_per_contact"]),
                       incoming_spin=float(shots.get("incoming_spin", 0.0)), progress=progress)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m saltpipe.verification.lammps",
        description="Cross-check saltpipe's impact shots against LAMMPS (gran/hooke) on the "
                    "same shots; exit status 1 if a row fails, 2 if LAMMPS is missing.")
    parser.add_argument("--configfile", help="a saltpipe config (contact, bed, impact_shots, "
                        "verification); default: the schema's defaults")
    parser.add_argument("--shots", type=int, help="shots per angle (verification.shots_per_angle)")
    parser.add_argument("--angles", type=float, nargs="+", help="impact angles [degree]")
    parser.add_argument("--lmp", help="LAMMPS executable (default: $SALTPIPE_LMP or lmp)")
    parser.add_argument("--output", help="also write the result as netCDF here")
    args = parser.parse_args(argv)
    section = settings(args.configfile)
    if args.shots is not None:
        section["verification"]["shots_per_angle"] = args.shots
    if args.angles:
        section["verification"]["angles"] = args.angles
    try:
        start = time.perf_counter()
        result = run_from_settings(section, args.lmp, lambda done, total, angle: print(
            f"angle {angle:g} deg done ({done}/{total}, {time.perf_counter() - start:.1f} s)",
            file=sys.stderr, flush=True))
    except LammpsNotFound as err:
        print(f"saltpipe: {err}", file=sys.stderr)
        return 2
    print(format_table(result))
    if args.output:
        from .. import io

        io.write_netcdf(io.lammps_verification_dataset(result, section), args.output,
                        kind="lammps_verification")
    return 0 if passed(result) else 1
