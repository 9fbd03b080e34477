"""Snakemake adapter: the sweep's three figures (sweep_scaling, sweep_map, sweep_flux) from
results/sweep.nc and, for the small multiples, each case's numerical PT and DC files.

By hand: python workflow/scripts/fig_sweep.py --configfile FILE
"""
from pathlib import Path

from saltpipe import io
from saltpipe.plotting import sweep
from saltpipe.workflow import save_figures, snakemake_object

if __name__ == "__main__":
    snakemake = snakemake_object("fig_sweep", globals())
    ds = io.read_pipeline_file(snakemake.input.sweep, "sweep")
    numerics = {Path(p).stem: io.read_pipeline_file(p, "pt_numeric") for p in snakemake.input.numeric}
    dcs = {Path(p).stem: io.read_pipeline_file(p, "dc_case") for p in snakemake.input.dc}
    save_figures((getattr(sweep, name)(ds, *((numerics, dcs) if name == "sweep_flux" else ()))
                  for name in snakemake.params.figures), snakemake.output, snakemake.params.dpi)
