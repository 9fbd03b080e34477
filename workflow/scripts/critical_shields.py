"""Snakemake adapter of saltpipe.stages.critical_shields.

By hand: python workflow/scripts/critical_shields.py [--configfile FILE]
"""
from saltpipe import stages

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("critical_shields", **command_line())
    stages.configure_logging(snakemake.log[0])
    stages.critical_shields(dict(snakemake.params.config), snakemake.output[0],
                            law_path=snakemake.input.get("law"))
