"""Snakemake adapter of saltpipe.stages.stability."""
from saltpipe import stages

if __name__ == "__main__":
    stages.configure_logging(snakemake.log[0])  # noqa: F821 (injected by Snakemake)
    stages.stability(dict(snakemake.params.config), snakemake.input.analytic,  # noqa: F821
                     snakemake.input.numeric, snakemake.output[0],  # noqa: F821
                     dc_path=snakemake.input.get("dc"))  # noqa: F821
