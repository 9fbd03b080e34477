"""Snakemake adapter: work-precision figure of the DC runs."""
from saltpipe import io, plotting
from saltpipe.plotting.dc import work_precision

if __name__ == "__main__":
    studies = [io.open_dataset(p) for p in snakemake.input]  # noqa: F821 (injected by Snakemake)
    plotting.save(work_precision(studies), snakemake.output, dpi=snakemake.params.dpi)  # noqa: F821
