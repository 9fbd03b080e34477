"""Snakemake adapter of saltpipe.stages.report.

By hand: python workflow/scripts/report.py [--configfile FILE]
"""
from saltpipe import stages

if __name__ == "__main__":
    if "snakemake" not in globals():   # run by hand, not by Snakemake
        from saltpipe.workflow import command_line, mock_snakemake

        snakemake = mock_snakemake("report", **command_line())
    stages.configure_logging(snakemake.log[0])
    inputs = {k: list(v) if not isinstance(v, str) else v
              for k, v in snakemake.input.items()}
    stages.report(inputs, snakemake.params.main_case, snakemake.params.benchmarks,
                  snakemake.output.html, snakemake.params.benchmark_logs)
