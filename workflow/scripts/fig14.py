"""Snakemake adapter: figure 14 from the numerical and analytical PT of its cases and, if the
rule has a `dc` input, the DC case datasets of those cases that have one (matched to the
cases by their St, Sh attributes).

By hand: python workflow/scripts/fig14.py [--configfile FILE]
"""
from saltpipe import io, plotting, stages
from saltpipe.plotting.pt import fig14

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("fig14", **command_line())
    stages.configure_logging(snakemake.log[0])
    numerics = [io.open_dataset(p) for p in snakemake.input.numeric]
    analytics = [io.open_dataset(p) for p in snakemake.input.analytic]
    dcs = None
    if "dc" in snakemake.input.keys():
        paths = snakemake.input.dc
        dcs = [io.open_dataset(p) for p in ([paths] if isinstance(paths, str) else paths)]
    fig = fig14(numerics, analytics, dcs)
    plotting.save(fig, snakemake.output, dpi=snakemake.params.dpi)
