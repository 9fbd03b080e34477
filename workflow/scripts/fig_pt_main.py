"""Snakemake adapter: figures 3-8 from the main case's numerical PT, its analytical PT
(figures 3-6) and, if the rule has a `dc` input (with_dc on), the DC case dataset.

By hand: python workflow/scripts/fig_pt_main.py [--configfile FILE] nn=03
"""
from saltpipe import io, plotting
from saltpipe.plotting import pt

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("fig_pt_main", **command_line())
    nn = snakemake.wildcards.nn
    numeric = io.open_dataset(snakemake.input.numeric)
    has_dc = "dc" in snakemake.input.keys()
    dc = io.open_dataset(snakemake.input.dc) if has_dc else None
    draw = getattr(pt, f"fig{nn}")
    if nn in ("07", "08"):
        fig = draw(numeric, dc=dc)
    else:
        fig = draw(io.open_dataset(snakemake.input.analytic), numeric, dc=dc)
    plotting.save(fig, snakemake.output, dpi=snakemake.params.dpi)
