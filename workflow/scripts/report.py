"""Snakemake adapter of saltpipe.stages.report (runs by hand too: see the function)."""
from saltpipe import stages

if __name__ == "__main__":
    stages.configure_logging(snakemake.log[0])  # noqa: F821 (injected by Snakemake)
    inputs = {k: list(v) if not isinstance(v, str) else v  # noqa: F821
              for k, v in snakemake.input.items()}  # noqa: F821
    stages.report(inputs, snakemake.params.main_case, snakemake.params.benchmarks,  # noqa: F821
                  snakemake.output.html)  # noqa: F821
