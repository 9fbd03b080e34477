# The workflow profile: Snakemake reads it on every `snakemake` run of this workflow
# (profiles/default beside the Snakefile: its documented --workflow-profile default), before
# any argument given on the command line, which replaces a value set here.
#
# configfile: the config a run uses when it names none. A --configfile given on the command
# line takes its place, so that each file under config/ is a complete config on its own;
# --config values are merged over whichever file is in use (docs/users-guide.md, "Which
# config a run uses"). The path is relative to this folder, so it holds from any directory.
configfile: ../../config/config.yaml
