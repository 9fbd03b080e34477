"""Snakemake adapter of saltpipe.stages.dc_case."""
from saltpipe import stages

if __name__ == "__main__":
    stages.configure_logging(snakemake.log[0])  # noqa: F821 (injected by Snakemake)
    stages.dc_case(dict(snakemake.params.config), list(snakemake.input),  # noqa: F821
                   snakemake.output[0])  # noqa: F821
