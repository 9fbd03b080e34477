"""Snakemake adapter: figures 7 and 8 (the numerical PT's profiles and, if the rule
has a `dc` input, the DC profiles); one job draws both.

By hand: python workflow/scripts/fig_pt_profiles.py [--configfile FILE]
"""
from saltpipe import io, plotting, stages
from saltpipe.plotting import pt

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("fig_pt_profiles", **command_line())
    stages.configure_logging(snakemake.log[0])
    numeric = io.open_dataset(snakemake.input.numeric)
    dc = io.open_dataset(snakemake.input.dc) if "dc" in snakemake.input.keys() else None
    formats = len(snakemake.output) // len(snakemake.params.figures)
    for k, nn in enumerate(snakemake.params.figures):
        fig = getattr(pt, f"fig{nn}")(numeric, dc=dc)
        plotting.save(fig, snakemake.output[k * formats:(k + 1) * formats], dpi=snakemake.params.dpi)
