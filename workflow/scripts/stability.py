"""Snakemake adapter of saltpipe.stages.stability_classification."""
from saltpipe import stages

if __name__ == "__main__":
    stages.configure_logging(snakemake.log[0])  # noqa: F821 (injected by Snakemake)
    stages.stability_classification(dict(snakemake.params.config),  # noqa: F821
                                    snakemake.input.analytic, snakemake.input.numeric,  # noqa: F821
                                    snakemake.output[0],  # noqa: F821
                                    dc_path=snakemake.input.get("dc"))  # noqa: F821
