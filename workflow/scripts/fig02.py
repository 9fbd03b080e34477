"""Snakemake adapter: figure 2 of the paper from the rebound-law dataset and, if the rule has
a `dc_run` input, the bed impacts of that DC run beside the shots arriving with
that run's spin (`spin`)."""
from saltpipe import io, plotting
from saltpipe.plotting.rebound import fig02

if __name__ == "__main__":
    law = io.open_dataset(snakemake.input.law)  # noqa: F821 (injected by Snakemake)
    has_run = "dc_run" in snakemake.input.keys()  # noqa: F821
    dc_run = io.open_dataset(snakemake.input.dc_run) if has_run else None  # noqa: F821
    spin = io.open_dataset(snakemake.input.spin) if has_run else None  # noqa: F821
    plotting.save(fig02(law, dc_run, spin), snakemake.output,  # noqa: F821
                  dpi=snakemake.params.dpi)  # noqa: F821
