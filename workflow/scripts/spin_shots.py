"""Snakemake adapter of saltpipe.stages.spin_shots."""
from saltpipe import stages

if __name__ == "__main__":
    stages.configure_logging(snakemake.log[0])  # noqa: F821 (injected by Snakemake)
    stages.spin_shots(dict(snakemake.params.config), snakemake.input.run,  # noqa: F821
                      snakemake.output[0])  # noqa: F821
