"""The job of dc_run and the rules made from it (study_run, threshold_run, dc_check_run):
saltpipe.stages.dc_run (resumes from its checkpoint), handed to a warm worker process
(saltpipe.worker: the imports and numba's kernels loaded once for many runs, the same
bits); SALTPIPE_WORKERS=0 runs it here.

The rule runs this file as a plain program, not as a Snakemake script, whose preamble would
import Snakemake (0.25 s a job): it gets the run on its command line,

    python workflow/scripts/dc_run.py --section JSON --pt JSON --output FILE
                                      --checkpoint FILE --log FILE

By hand: python workflow/scripts/dc_run.py [--configfile FILE] case=St100_Sh0.05 value=0.012
"""
import os

os.environ.setdefault("NUMBA_NUM_THREADS", "1")   # one process per core (docs/numerics.md)

import argparse  # noqa: E402
import json  # noqa: E402
import sys  # noqa: E402

from saltpipe import worker  # noqa: E402  (the standard library only: a thin job)


def run_here(kwargs: dict, log: str) -> int:
    """The run in this process (no worker): as the worker runs it."""
    from saltpipe import io, stages

    stages.configure_logging(log)
    try:
        stages.dc_run(**kwargs)
    except io.RunLocked as err:      # another process runs it: say so, no traceback
        stages.log.error("%s", err)
        sys.exit(f"saltpipe: {err}")
    return 0


def job_arguments(argv) -> tuple[dict, str]:
    """stages.dc_run's keywords and the log, from the rule's command line."""
    parser = argparse.ArgumentParser(description="One DC run of the workflow (rule dc_run).")
    parser.add_argument("--section", required=True, help="the run's section (JSON)")
    parser.add_argument("--pt", required=True, help="its PT files (JSON: numeric_path, main_numeric_path)")
    parser.add_argument("--output", required=True)
    parser.add_argument("--checkpoint", required=True)
    parser.add_argument("--log", required=True)
    args = parser.parse_args(argv)
    kwargs = {"section": json.loads(args.section), "output": args.output,
              "checkpoint": args.checkpoint, **json.loads(args.pt)}
    return kwargs, args.log


def by_hand(argv) -> tuple[dict, str]:
    """The same from a job of the workflow, chosen by its wildcards (mock_snakemake)."""
    from saltpipe.workflow import command_line, mock_snakemake

    job = mock_snakemake("dc_run", **command_line(argv))
    kwargs = {"section": dict(job.params.config), "output": job.output[0],
              "checkpoint": job.params.checkpoint,
              "numeric_path": job.input.get("numeric"),
              "main_numeric_path": job.input.get("main_numeric")}
    return kwargs, job.log[0]


if __name__ == "__main__":
    argv = sys.argv[1:]
    kwargs, log = job_arguments(argv) if "--section" in argv else by_hand(argv)
    sys.exit(worker.submit("dc_run", kwargs, log, inline=lambda: run_here(kwargs, log)))
