"""Results as xarray Datasets in netCDF (``from saltpipe import io``).

variables: the one table of names, units and long names; netcdf: writing, opening,
provenance; rebound, pt, dc, studies: the dataset builders of each model and study, which name and write
what the solvers computed (they compute no physics); results: a sweep's per-case files
read back as one object (open_results).
"""
from .variables import (  # noqa: F401
    VELOCITY, LENGTH, TIME, STRESS, RATE, VARIABLES, register, annotate, variables_markdown,
)
from .netcdf import (  # noqa: F401
    section_hash, git_commit, provenance, case_coords, make_dataset, write_netcdf, write_text_atomic,
    open_dataset, read_pipeline_file, OutputWriteError,
)
from .pipeline import KINDS, KIND_ATTRIBUTE, PipelineFileError, read_pipeline_json  # noqa: F401
from .rebound import (  # noqa: F401
    shots_dataset, shot_sets_from_dataset, law_dataset, rebound_law_from_dataset, sensitivity_dataset, robustness_dataset, shot_convergence_dataset, lammps_verification_dataset,
)
from .pt import (  # noqa: F401
    ANALYTIC_MEMBERS, analytic_family_dataset, trajectory_dataset, critical_shields_dataset, NUMERIC_PROFILES, numeric_family_dataset, stability_dataset, pt_convergence_dataset, pt_extremes_dataset, stable_pt_value, stable_member_nearest, in_law_range, above_unstable_pt, LAW_UNCERTAINTY_QUANTITIES, law_uncertainty_dataset,
)
from .checkpoint import (  # noqa: F401
    RunLocked, load_checkpoint, remove_stale_temporaries, run_lock, save_checkpoint,
)
from .dc import (  # noqa: F401
    dc_convergence_dataset, dc_extremes_dataset, dc_run_dataset, dc_case_dataset, dc_stability_variables, law_range_fraction, SMALL_IMPACT_ANGLE, small_angle_bounces,
)
from .studies import switch_study_dataset, threshold_study_dataset  # noqa: F401
from .sweep import case_row, open_sweep, sweep_dataset  # noqa: F401
from .results import open_results  # noqa: F401
