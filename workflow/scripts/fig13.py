"""Snakemake adapter: figure 13 of the paper from its dataset, with the rebound law's band
when the rule has a `law_uncertainty` input (the study on).

By hand: python workflow/scripts/fig13.py [--configfile FILE]
"""
from saltpipe import io
from saltpipe.plotting.analytic import fig13
from saltpipe.workflow import save_figures, snakemake_object

if __name__ == "__main__":
    snakemake = snakemake_object("fig13", globals())
    dataset = io.read_pipeline_file(snakemake.input.table, "critical_shields")
    band = (io.read_pipeline_file(snakemake.input.law_uncertainty, "law_uncertainty")
            if "law_uncertainty" in snakemake.input.keys() else None)
    save_figures(fig13(dataset, law_uncertainty=band), snakemake.output, snakemake.params.dpi)
