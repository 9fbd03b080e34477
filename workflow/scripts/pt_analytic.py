"""Snakemake adapter of saltpipe.stages.pt_analytic.

By hand: python workflow/scripts/pt_analytic.py [--configfile FILE] case=St100_Sh0.05
"""
from saltpipe import stages

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("pt_analytic", **command_line())
    stages.configure_logging(snakemake.log[0])
    stages.pt_analytic(dict(snakemake.params.config), snakemake.output[0],
                       law_path=snakemake.input.get("law"))
