"""Snakemake adapter: figures 3-6 from the main case's analytical and numerical PT
and, if the rule has a `dc` input (with_dc on), the DC case dataset; one job draws them all.
With a `law_uncertainty` input (the study on), figure 3 draws the rebound law's band.

By hand: python workflow/scripts/fig_pt_main.py [--configfile FILE]
"""
from saltpipe import io
from saltpipe.plotting import pt
from saltpipe.workflow import save_figures, snakemake_object

if __name__ == "__main__":
    snakemake = snakemake_object("fig_pt_main", globals())
    numeric = io.read_pipeline_file(snakemake.input.numeric, "pt_numeric")
    analytic = io.read_pipeline_file(snakemake.input.analytic, "pt_analytic")
    dc = io.read_pipeline_file(snakemake.input.dc, "dc_case") if "dc" in snakemake.input.keys() else None
    band = ({"law_uncertainty": io.read_pipeline_file(snakemake.input.law_uncertainty, "law_uncertainty")}
            if "law_uncertainty" in snakemake.input.keys() else {})
    save_figures((getattr(pt, f"fig{nn}")(analytic, numeric, dc=dc, **(band if nn == "03" else {}))
                  for nn in snakemake.params.figures), snakemake.output, snakemake.params.dpi)
