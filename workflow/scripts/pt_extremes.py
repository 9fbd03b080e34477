"""Snakemake adapter of saltpipe.stages.pt_extremes (runs by hand too)."""
from saltpipe import stages

if __name__ == "__main__":
    stages.configure_logging(snakemake.log[0])  # noqa: F821 (injected by Snakemake)
    stages.pt_extremes(dict(snakemake.params.config), snakemake.output[0],  # noqa: F821
                       law_path=snakemake.input.get("law"))  # noqa: F821
