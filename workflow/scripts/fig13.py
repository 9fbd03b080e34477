"""Snakemake adapter: figure 13 of the paper from its dataset, with the rebound law's band
when the rule has a `law_uncertainty` input (the study on).

By hand: python workflow/scripts/fig13.py [--configfile FILE]
"""
from saltpipe import io, plotting, stages
from saltpipe.plotting.analytic import fig13

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("fig13", **command_line())
    stages.configure_logging(snakemake.log[0])
    dataset = io.open_dataset(snakemake.input.table)
    band = (io.open_dataset(snakemake.input.law_uncertainty)
            if "law_uncertainty" in snakemake.input.keys() else None)
    plotting.save(fig13(dataset, law_uncertainty=band), snakemake.output, dpi=snakemake.params.dpi)
