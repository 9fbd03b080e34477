"""Snakemake adapter: figure 14 from the numerical and analytical PT of its cases and, if the
rule has a `dc` input, the DC case datasets of those cases that have one (matched to the
cases by their St, Sh attributes).

By hand: python workflow/scripts/fig14.py [--configfile FILE]
"""
from saltpipe import io
from saltpipe.plotting.pt import fig14
from saltpipe.workflow import save_figures, snakemake_object

if __name__ == "__main__":
    snakemake = snakemake_object("fig14", globals())
    numerics = [io.read_pipeline_file(p, "pt_numeric") for p in snakemake.input.numeric]
    analytics = [io.read_pipeline_file(p, "pt_analytic") for p in snakemake.input.analytic]
    dcs = None
    if "dc" in snakemake.input.keys():
        paths = snakemake.input.dc
        dcs = [io.read_pipeline_file(p, "dc_case") for p in ([paths] if isinstance(paths, str) else paths)]
    fig = fig14(numerics, analytics, dcs)
    save_figures(fig, snakemake.output, snakemake.params.dpi)
