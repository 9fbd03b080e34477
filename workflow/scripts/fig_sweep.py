"""Snakemake adapter: the sweep's three figures (sweep_scaling, sweep_map, sweep_flux) from
results/sweep.nc and, for the small multiples, each case's numerical PT and DC files.

By hand: python workflow/scripts/fig_sweep.py --configfile FILE
"""
from pathlib import Path

from saltpipe import io, plotting, stages
from saltpipe.plotting import sweep

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("fig_sweep", **command_line())
    stages.configure_logging(snakemake.log[0])
    ds = io.open_dataset(snakemake.input.sweep)
    numerics = {Path(p).stem: io.open_dataset(p) for p in snakemake.input.numeric}
    dcs = {Path(p).stem: io.open_dataset(p) for p in snakemake.input.dc}
    formats = len(snakemake.output) // len(snakemake.params.figures)
    for k, name in enumerate(snakemake.params.figures):
        args = (numerics, dcs) if name == "sweep_flux" else ()
        fig = getattr(sweep, name)(ds, *args)
        plotting.save(fig, snakemake.output[k * formats:(k + 1) * formats], dpi=snakemake.params.dpi)
