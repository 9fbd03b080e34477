"""Snakemake adapter: figure 2 of the paper from the rebound-law dataset and, if the rule has
a `spin` input (figures.with_dc), the spin shots and the bed impacts of their DC run."""
from saltpipe import io, plotting
from saltpipe.plotting.rebound import fig02

if __name__ == "__main__":
    law = io.open_dataset(snakemake.input.law)  # noqa: F821 (injected by Snakemake)
    has_spin = "spin" in snakemake.input.keys()  # noqa: F821
    spin = io.open_dataset(snakemake.input.spin) if has_spin else None  # noqa: F821
    plotting.save(fig02(law, spin), snakemake.output, dpi=snakemake.params.dpi)  # noqa: F821
