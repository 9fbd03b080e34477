"""The status of a DC run (dc.results, dc.run): its codes, their CF flag names and their
classes. Constants only, so that readers of the files (io, the report, the sweep's
answers) need not load the numba kernels."""

STATUS_CONVERGED = 0
STATUS_NOT_STEADY = 1
STATUS_FAILED = 2
#: a particle rose above the fluid grid (dc.grid_height above the fluid origin), where the
#: model's U is its unbounded linear extension: the run is ended there (runaway())
STATUS_RUNAWAY = 3
#: steady, every check of the audit (dc/audit.py) within its bounds but one or more past
#: their warning bound: counts as converged
STATUS_WARNED = 4
#: a check of the audit past its failure bound: counts as failed
STATUS_INVALID = 5
STATUS_FLAGS = {STATUS_CONVERGED: "converged", STATUS_NOT_STEADY: "not_steady",
                STATUS_FAILED: "failed_stalled_particles", STATUS_RUNAWAY: "runaway",
                STATUS_WARNED: "converged_with_warnings", STATUS_INVALID: "invalid_numerics"}
#: the statuses that count as converged (the report, the stability file, the figures)
CONVERGED_STATUSES = (STATUS_CONVERGED, STATUS_WARNED)
#: the statuses by class (the audit's three verdicts on a run: the report's tables, the
#: figures' markers, the sweep's counts)
STATUS_CLASSES = {"converged": (STATUS_CONVERGED,), "with_warnings": (STATUS_WARNED,),
                  "not_converged": (STATUS_NOT_STEADY, STATUS_FAILED, STATUS_RUNAWAY,
                                    STATUS_INVALID)}
