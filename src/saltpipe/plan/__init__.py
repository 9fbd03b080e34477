"""`saltpipe plan`: a cost estimate of a run before it runs (the jobs per rule, their time,
the wall time on N cores).

Modules: `sizes` (each job's size in the units its cost grows with: a DC run's flight and
contact steps, the numerical PT's members and their w, shots x n_c), `model` (seconds from
sizes, the stored defaults in saltpipe/data/cost_model.yaml, and their refit on a run's
benchmark files), `schedule` (the wall time of a DAG on N cores), `estimate` (a run's jobs,
from saltpipe.workflow.scheduled_jobs, with the grids known only after a checkpoint filled
in from the analytical PT's fold) and `command` (the command line).
"""
