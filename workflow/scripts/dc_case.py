"""Snakemake adapter of saltpipe.stages.dc_case.

By hand: python workflow/scripts/dc_case.py [--configfile FILE] case=St100_Sh0.05
"""
from saltpipe import stages

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("dc_case", **command_line())
    stages.configure_logging(snakemake.log[0])
    section = dict(snakemake.params.config)
    stages.dc_case(section, list(snakemake.input.runs), snakemake.output[0],
                   numeric_path=snakemake.input.numeric,
                   check_paths=dict(zip(section.pop("checks"), snakemake.input.checks)))
