"""Snakemake adapter of saltpipe.stages.rebound_law (runs by hand too)."""
from saltpipe import stages

if __name__ == "__main__":
    stages.configure_logging(snakemake.log[0])  # noqa: F821 (injected by Snakemake)
    stages.rebound_law(dict(snakemake.params.config), snakemake.input.shots,  # noqa: F821
                       snakemake.output[0])  # noqa: F821
