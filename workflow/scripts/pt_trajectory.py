"""Snakemake adapter of saltpipe.stages.pt_trajectory.

By hand: python workflow/scripts/pt_trajectory.py [--configfile FILE]
"""
from saltpipe import stages

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("pt_trajectory", **command_line())
    stages.configure_logging(snakemake.log[0])
    stages.pt_trajectory(dict(snakemake.params.config), snakemake.output[0],
                         law_path=snakemake.input.get("law"))
