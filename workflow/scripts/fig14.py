"""Snakemake adapter: figure 14 from the numerical and analytical PT of its cases and, if the
rule has a `dc` input, the DC case datasets of those cases that have one (matched to the
cases by their St, Sh attributes)."""
from saltpipe import io, plotting
from saltpipe.plotting.pt import fig14

if __name__ == "__main__":
    numerics = [io.open_dataset(p) for p in snakemake.input.numeric]  # noqa: F821
    analytics = [io.open_dataset(p) for p in snakemake.input.analytic]  # noqa: F821
    dcs = None
    if "dc" in snakemake.input.keys():  # noqa: F821
        paths = snakemake.input.dc  # noqa: F821
        dcs = [io.open_dataset(p) for p in ([paths] if isinstance(paths, str) else paths)]
    fig = fig14(numerics, analytics, dcs)
    plotting.save(fig, snakemake.output, dpi=snakemake.params.dpi)  # noqa: F821
