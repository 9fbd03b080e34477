"""The Snakemake internals saltpipe reads (saltpipe.snakemake_internals), each called on a
tiny workflow of two rules: a Snakemake release that changes one fails here, loudly, before
mock_snakemake or `saltpipe plan` meet it."""
from types import SimpleNamespace

import pytest

from saltpipe.snakemake_internals import (SnakemakeInternalsChanged, dag_jobs, dependencies,
                                          loaded_workflow)

SNAKEFILE = """
rule all:
    input: expand("out/{n}.txt", n=[1, 2])

rule make:
    output: "out/{n}.txt"
    shell: "touch {output}"
"""


@pytest.fixture
def workflow_api(tmp_path, monkeypatch):
    from snakemake.api import SnakemakeApi
    from snakemake.settings.enums import Quietness
    from snakemake.settings.types import ConfigSettings, OutputSettings, ResourceSettings

    (tmp_path / "Snakefile").write_text(SNAKEFILE)
    monkeypatch.chdir(tmp_path)
    with SnakemakeApi(OutputSettings(quiet={Quietness.ALL})) as api:
        yield api.workflow(ResourceSettings(cores=1), ConfigSettings(),
                           snakefile=tmp_path / "Snakefile")


def test_the_loaded_workflow_and_its_dag_jobs(workflow_api, tmp_path):
    from snakemake.settings.types import DAGSettings

    workflow = loaded_workflow(workflow_api)
    assert sorted(rule.name for rule in workflow.rules) == ["all", "make"]
    jobs = dag_jobs(workflow_api.dag(DAGSettings(targets=frozenset(), forceall=True)))
    assert sorted((job.rule.name, dict(job.wildcards).get("n")) for job in jobs) == [
        ("all", None), ("make", "1"), ("make", "2")]
    waits = dict(zip(((job.rule.name, dict(job.wildcards).get("n")) for job in jobs),
                     dependencies(workflow_api, jobs)))
    names = [(job.rule.name, dict(job.wildcards).get("n")) for job in jobs]
    assert sorted(names[i] for i in waits[("all", None)]) == [("make", "1"), ("make", "2")]
    assert waits[("make", "1")] == waits[("make", "2")] == ()
    assert not (tmp_path / "out").exists()            # planned, not run


def test_a_missing_internal_is_named_with_the_snakemake_version():
    from snakemake import __version__

    with pytest.raises(SnakemakeInternalsChanged,
                       match=rf"Snakemake {__version__} changed WorkflowApi._workflow"):
        loaded_workflow(object())
    no_dag = SimpleNamespace(workflow_api=SimpleNamespace(_workflow=object()))
    with pytest.raises(SnakemakeInternalsChanged, match="Workflow._prepare_dag"):
        dag_jobs(no_dag)
    old = SimpleNamespace(_prepare_dag=lambda forceall: None, _build_dag=lambda: None)
    with pytest.raises(SnakemakeInternalsChanged, match="no ignore_incomplete, lock_warn_only"):
        dag_jobs(SimpleNamespace(workflow_api=SimpleNamespace(_workflow=old)))
