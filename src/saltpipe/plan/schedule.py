"""The wall time of a DAG of jobs on N cores: a list-scheduling estimate.

Every job takes one core (the workflow's rules are single-threaded). The schedule starts
each job as soon as a core is free and the jobs it needs have finished; among the ready
jobs it starts first the one with the longest path to the end of the DAG (its own time
included), then the one listed first. Its length lies between max(critical path,
total / N) and critical path + total / N (Graham's bound), and it is what Snakemake's
greedy scheduler does up to its order of ready jobs.
"""
from __future__ import annotations

import heapq


def _check(durations, needs) -> None:
    if len(durations) != len(needs):
        raise ValueError(f"{len(durations)} durations for {len(needs)} jobs")
    for i, deps in enumerate(needs):
        bad = [d for d in deps if not 0 <= d < len(durations) or d == i]
        if bad:
            raise ValueError(f"job {i} needs {bad}: not other jobs of the list "
                             f"(0 to {len(durations) - 1})")


def _order(needs) -> list[int]:
    """The jobs in an order where each comes after those it needs; ValueError on a cycle."""
    users = [[] for _ in needs]
    missing = [len(set(d)) for d in needs]
    for i, deps in enumerate(needs):
        for d in set(deps):
            users[d].append(i)
    ready = [i for i, m in enumerate(missing) if m == 0]
    order = []
    while ready:
        i = ready.pop()
        order.append(i)
        for u in users[i]:
            missing[u] -= 1
            if missing[u] == 0:
                ready.append(u)
    if len(order) != len(needs):
        raise ValueError("the jobs' dependencies have a cycle")
    return order


def path_to_end(durations, needs) -> list[float]:
    """For each job, the longest chain of jobs from its start to the end of the DAG."""
    _check(durations, needs)
    users = [[] for _ in needs]
    for i, deps in enumerate(needs):
        for d in set(deps):
            users[d].append(i)
    level = [0.0] * len(durations)
    for i in reversed(_order(needs)):
        level[i] = durations[i] + max((level[u] for u in users[i]), default=0.0)
    return level


def critical_path(durations, needs) -> float:
    """The longest chain of dependent jobs: the wall time on unlimited cores."""
    return max(path_to_end(durations, needs), default=0.0)


def list_schedule(durations, needs, cores: int) -> tuple[float, list[float]]:
    """(the schedule's length, each job's start time) on `cores` cores (module docstring)."""
    if cores < 1:
        raise ValueError(f"cores = {cores}: at least 1")
    level = path_to_end(durations, needs)
    missing = [len(set(d)) for d in needs]
    users = [[] for _ in needs]
    for i, deps in enumerate(needs):
        for d in set(deps):
            users[d].append(i)
    ready = [(-level[i], i) for i, m in enumerate(missing) if m == 0]
    heapq.heapify(ready)
    running: list[tuple[float, int]] = []      # (finish time, job)
    start = [0.0] * len(durations)
    now = 0.0
    while ready or running:
        while ready and len(running) < cores:
            _, i = heapq.heappop(ready)
            start[i] = now
            heapq.heappush(running, (now + durations[i], i))
        now, done = heapq.heappop(running)
        finished = [done]
        while running and running[0][0] <= now:
            finished.append(heapq.heappop(running)[1])
        for i in finished:
            for u in users[i]:
                missing[u] -= 1
                if missing[u] == 0:
                    heapq.heappush(ready, (-level[u], u))
    return now, start
