"""Snakemake adapter: figure 2 of the paper from the rebound-law dataset and, if the rule has
a `dc_run` input, the bed impacts of that DC run beside the shots arriving with
that run's spin (`spin`).

By hand: python workflow/scripts/fig02.py [--configfile FILE]
"""
from saltpipe import io, plotting
from saltpipe.plotting.rebound import fig02

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("fig02", **command_line())
    law = io.open_dataset(snakemake.input.law)
    has_run = "dc_run" in snakemake.input.keys()
    dc_run = io.open_dataset(snakemake.input.dc_run) if has_run else None
    spin = io.open_dataset(snakemake.input.spin) if has_run else None
    plotting.save(fig02(law, dc_run, spin), snakemake.output,
                  dpi=snakemake.params.dpi)
