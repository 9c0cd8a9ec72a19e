"""Where a list of independent jobs runs: in this process, or as Ray tasks.

Both executors call the same ``fn(job, context)`` on the same jobs and return the results in
the jobs' order, so a report gathered from them is the same whichever ran it. ``context`` is
what every job shares (the bench's planners, models included): Ray stores it once in its
object store and hands it to each task, instead of pickling it into every task.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from adapark.distributed.cluster import connect

#: A job's function: ``fn(job, context)`` -> the job's result.
JobFn = Callable[[Any, Any], Any]

#: Called once per finished job (a progress bar's update).
Tick = Callable[[], None] | None

#: Times Ray runs a task again when the worker running it dies (Ray's task retries).
MAX_RETRIES = 3


class Executor:
    """Runs ``fn(job, context)`` for every job, one after another in this process; results in
    the order of ``jobs``. :class:`RayExecutor` runs them as Ray tasks instead."""

    def map(self, fn: JobFn, jobs: Sequence[Any], context: Any = None, tick: Tick = None) -> list:
        out = []
        for job in jobs:
            out.append(fn(job, context))
            if tick:
                tick()
        return out


#: The in-process executor (the default of ``adapark.bench.run``).
LocalExecutor = Executor


def _call(fn: JobFn, job: Any, context: Any) -> Any:
    return fn(job, context)


class RayExecutor(Executor):
    """Each job a Ray task (one CPU each), retried when its worker dies.

    ``address``: None starts a local Ray instance, ``"auto"`` or ``HOST:PORT`` joins a cluster
    (see :func:`adapark.distributed.connect`). ``tick`` counts finished tasks.
    """

    def __init__(self, address: str | None = None, num_cpus: int | None = None) -> None:
        self._ray = connect(address, num_cpus)
        self._task = self._ray.remote(num_cpus=1, max_retries=MAX_RETRIES)(_call)

    def map(self, fn: JobFn, jobs: Sequence[Any], context: Any = None, tick: Tick = None) -> list:
        ray = self._ray
        shared = ray.put(context)
        refs = [self._task.remote(fn, job, shared) for job in jobs]
        pending = list(refs)
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            if tick:
                for _ in done:
                    tick()
        return list(ray.get(refs))

    @property
    def cluster_cpus(self) -> int:
        """CPUs the cluster offers to tasks."""
        return int(self._ray.cluster_resources().get("CPU", 0))
