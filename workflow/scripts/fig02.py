"""Snakemake adapter: figure 2 of the paper from the rebound-law dataset and, if the rule has
a `spin` input (figures.with_dc), the spin shots and the bed impacts of their DC run.

By hand: python workflow/scripts/fig02.py [--configfile FILE]
"""
from saltpipe import io
from saltpipe.plotting.rebound import fig02
from saltpipe.workflow import save_figures, snakemake_object

if __name__ == "__main__":
    snakemake = snakemake_object("fig02", globals())
    law = io.read_pipeline_file(snakemake.input.law, "rebound_law")
    has_spin = "spin" in snakemake.input.keys()
    spin = io.read_pipeline_file(snakemake.input.spin, "spin_shots") if has_spin else None
    save_figures(fig02(law, spin), snakemake.output, snakemake.params.dpi)
