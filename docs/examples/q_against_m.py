"""Flux Q against hold-up M: one case's DC runs (with their errors) beside its numerical PT.

    python docs/examples/q_against_m.py results/dc/St100_Sh0.05.nc \
        results/pt_numeric/St100_Sh0.05.nc q_against_m.png

Uses only xarray and matplotlib: the files are plain netCDF (CF-1.10), every variable with
its `units`, `scale` and `long_name` (docs/variables.md).
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import xarray as xr  # noqa: E402


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dc", help="a case's DC dataset, results/dc/<case>.nc")
    parser.add_argument("numeric", help="the same case's numerical PT, results/pt_numeric/<case>.nc")
    parser.add_argument("output", help="the figure to write (.png, .pdf, ...)")
    args = parser.parse_args(argv)

    with xr.open_dataset(args.dc) as dc, xr.open_dataset(args.numeric) as pt:
        fig, ax = plt.subplots(figsize=(5, 3.5))
        # the numerical PT family, ordered along w; its stable branch solid
        for stable, style, label in ((1, "-", "numerical PT, stable"),
                                     (0, "--", "numerical PT, unstable")):
            family = pt[["hold_up", "flux", "stable"]]
            branch = family.where(family["stable"] == stable, drop=True)
            ax.plot(branch["hold_up"], branch["flux"], style, color="k", label=label)
        # one point per DC run: the simulated hold-up (not hold_up_target) and the mean flux
        ax.errorbar(dc["hold_up"], dc["flux"], yerr=dc["flux_err"], fmt="s", color="C3",
                    label="DC")
        # (a scaled quantity has units "1" and its scale, e.g. "rho_p d", in `scale`)
        ax.set(xscale="log", yscale="log",
               xlabel=f"$M$ ({dc['hold_up'].attrs.get('scale', dc['hold_up'].attrs['units'])})",
               ylabel=f"$Q$ ({dc['flux'].attrs.get('scale', dc['flux'].attrs['units'])})",
               title=f"St = {dc.attrs['St']:g}, Sh = {dc.attrs['Sh']:g}")
        ax.legend()
        fig.tight_layout()
        fig.savefig(args.output)
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
