"""The README's path into the workflow, and its config checked before Snakemake starts:
`saltpipe check` (a config's files and --config values read and validated, nothing run) and
`saltpipe run` (what `make reproduce` calls: the same check, then `snakemake` with the same
arguments). Neither imports Snakemake before the config is found good.
"""
