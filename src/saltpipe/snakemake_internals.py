"""Every use saltpipe makes of Snakemake's internals, here and nowhere else.

Snakemake's public API (snakemake.api) runs a workflow, or prints its DAG, but does not hand
out the loaded workflow or its jobs, which saltpipe.workflow needs to run one job's script by
hand (mock_snakemake) and to list the jobs a target schedules (scheduled_jobs, `saltpipe
plan`). Both come from private attributes that a Snakemake release may change or remove:

- WorkflowApi._workflow: the loaded workflow (its rules, its config);
- Workflow._prepare_dag(...) and Workflow._build_dag(): the DAG, as printdag builds it,
  after which Workflow.dag.jobs holds its jobs and Workflow.dag.dependencies[job] the jobs
  each one waits for.

The workflow itself (the Snakefile, the rules, the config) uses none of them. Each access
turns a change into SnakemakeInternalsChanged, naming what is missing and the Snakemake
version; tests/test_snakemake_internals.py calls every one of them, so a release that
changes one fails there first.
"""
from __future__ import annotations

import inspect

#: the keywords saltpipe passes to Workflow._prepare_dag
PREPARE_DAG_KEYWORDS = ("forceall", "ignore_incomplete", "lock_warn_only", "nolock")


class SnakemakeInternalsChanged(RuntimeError):
    """A Snakemake internal that saltpipe.workflow reads is missing or has changed."""


def _changed(what: str, err: Exception | None = None) -> SnakemakeInternalsChanged:
    from snakemake import __version__ as version

    return SnakemakeInternalsChanged(
        f"Snakemake {version} changed {what}, which saltpipe reads (saltpipe."
        f"snakemake_internals){f': {err}' if err else ''}. The workflow itself still runs; "
        "running a script by hand and `saltpipe plan` need a Snakemake whose internals "
        "tests/test_snakemake_internals.py accepts (the lock file's: docs/install.md)")


def loaded_workflow(workflow_api):
    """The Workflow of a snakemake.api WorkflowApi (its Snakefile read, its config set)."""
    try:
        return workflow_api._workflow
    except AttributeError as err:
        raise _changed("WorkflowApi._workflow", err) from err


def dag_jobs(dag_api) -> list:
    """The jobs of a snakemake.api DAGApi's DAG (its targets and forceall as set in its
    DAGSettings), built as `snakemake --printdag` builds it, with no lock taken."""
    workflow = loaded_workflow(dag_api.workflow_api)
    try:
        prepare, build = workflow._prepare_dag, workflow._build_dag
    except AttributeError as err:
        raise _changed("Workflow._prepare_dag / Workflow._build_dag", err) from err
    missing = [k for k in PREPARE_DAG_KEYWORDS if k not in inspect.signature(prepare).parameters]
    if missing:
        raise _changed(f"the keywords of Workflow._prepare_dag (no {', '.join(missing)})")
    prepare(forceall=True, ignore_incomplete=True, lock_warn_only=True, nolock=True)
    build()
    try:
        return list(workflow.dag.jobs)
    except AttributeError as err:
        raise _changed("Workflow.dag.jobs", err) from err


def dependencies(workflow_api, jobs: list) -> list[tuple[int, ...]]:
    """For each of `jobs` (dag_jobs' list, of the DAG built in workflow_api), the indices in
    `jobs` of the jobs it waits for, in increasing order."""
    index = {job: i for i, job in enumerate(jobs)}
    try:
        waits = loaded_workflow(workflow_api).dag.dependencies
        return [tuple(sorted(index[d] for d in waits[job] if d in index)) for job in jobs]
    except (AttributeError, KeyError, TypeError) as err:
        raise _changed("Workflow.dag.dependencies", err) from err
