"""Snakemake adapter of saltpipe.stages.stability.

By hand: python workflow/scripts/stability.py [--configfile FILE] case=St100_Sh0.05
"""
from saltpipe import stages

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("stability", **command_line())
    stages.configure_logging(snakemake.log[0])
    stages.stability(dict(snakemake.params.config), snakemake.input.analytic,
                     snakemake.input.numeric, snakemake.output[0],
                     dc_path=snakemake.input.get("dc"))
