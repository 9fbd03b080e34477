"""Snakemake adapter: figures 7 and 8 (the numerical PT's profiles and, if the rule
has a `dc` input, the DC profiles); one job draws both.

By hand: python workflow/scripts/fig_pt_profiles.py [--configfile FILE]
"""
from saltpipe import io
from saltpipe.plotting import pt
from saltpipe.workflow import save_figures, snakemake_object

if __name__ == "__main__":
    snakemake = snakemake_object("fig_pt_profiles", globals())
    numeric = io.read_pipeline_file(snakemake.input.numeric, "pt_numeric")
    dc = io.read_pipeline_file(snakemake.input.dc, "dc_case") if "dc" in snakemake.input.keys() else None
    save_figures((getattr(pt, f"fig{nn}")(numeric, dc=dc) for nn in snakemake.params.figures),
                 snakemake.output, snakemake.params.dpi)
