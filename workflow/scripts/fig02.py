"""Snakemake adapter: figure 2 of the paper from the rebound-law dataset and, if the rule has
a `spin` input (figures.with_dc), the spin shots and the bed impacts of their DC run.

By hand: python workflow/scripts/fig02.py [--configfile FILE]
"""
from saltpipe import io, plotting, stages
from saltpipe.plotting.rebound import fig02

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("fig02", **command_line())
    stages.configure_logging(snakemake.log[0])
    law = io.open_dataset(snakemake.input.law)
    has_spin = "spin" in snakemake.input.keys()
    spin = io.open_dataset(snakemake.input.spin) if has_spin else None
    plotting.save(fig02(law, spin), snakemake.output, dpi=snakemake.params.dpi)
