"""Snakemake adapter of saltpipe.stages.dc_run (resumes from its checkpoint)."""
import os

os.environ.setdefault("NUMBA_NUM_THREADS", "1")   # one process per core (docs/numerics.md)

from saltpipe import stages  # noqa: E402

if __name__ == "__main__":
    stages.configure_logging(snakemake.log[0])  # noqa: F821 (injected by Snakemake)
    stages.dc_run(dict(snakemake.params.config), snakemake.output[0],  # noqa: F821
                  checkpoint=snakemake.params.checkpoint)  # noqa: F821
