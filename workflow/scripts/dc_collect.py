"""Snakemake adapter of saltpipe.stages.dc_collect."""
from saltpipe import stages

if __name__ == "__main__":
    stages.configure_logging(snakemake.log[0])  # noqa: F821 (injected by Snakemake)
    stages.dc_collect(dict(snakemake.params.config), list(snakemake.input),  # noqa: F821
                      snakemake.output[0])  # noqa: F821
