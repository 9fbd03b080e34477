"""Snakemake adapter: figures 3-6 from the main case's analytical and numerical PT
and, if the rule has a `dc` input (with_dc on), the DC case dataset; one job draws them all.
With a `law_uncertainty` input (the study on), figure 3 draws the rebound law's band.

By hand: python workflow/scripts/fig_pt_main.py [--configfile FILE]
"""
from saltpipe import io, plotting, stages
from saltpipe.plotting import pt

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("fig_pt_main", **command_line())
    stages.configure_logging(snakemake.log[0])
    numeric = io.open_dataset(snakemake.input.numeric)
    analytic = io.open_dataset(snakemake.input.analytic)
    dc = io.open_dataset(snakemake.input.dc) if "dc" in snakemake.input.keys() else None
    band = ({"law_uncertainty": io.open_dataset(snakemake.input.law_uncertainty)}
            if "law_uncertainty" in snakemake.input.keys() else {})
    formats = len(snakemake.output) // len(snakemake.params.figures)
    for k, nn in enumerate(snakemake.params.figures):
        fig = getattr(pt, f"fig{nn}")(analytic, numeric, dc=dc, **(band if nn == "03" else {}))
        plotting.save(fig, snakemake.output[k * formats:(k + 1) * formats], dpi=snakemake.params.dpi)
