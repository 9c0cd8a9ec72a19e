"""Where a list of independent jobs runs: in this process, or as Ray tasks.

Both executors call the same ``fn(job, context)`` on the same jobs and return the results in
the jobs' order, so a report gathered from them is the same whichever ran it. ``context`` is
what every job shares (the bench's planners, models included): Ray stores it once in its
object store and hands it to each task, instead of pickling it into every task.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any, Protocol, TypeVar

from adapark.distributed.cluster import connect

J = TypeVar("J")
R = TypeVar("R")

#: Times Ray runs a task again when the worker running it dies (Ray's task retries).
MAX_RETRIES = 3


class Executor(Protocol):
    """Runs ``fn(job, context)`` for every job; results in the order of ``jobs``."""

    def map(
        self,
        fn: Callable[[J, Any], R],
        jobs: Sequence[J],
        context: Any = None,
        tick: Callable[[], None] | None = None,
    ) -> list[R]: ...


class LocalExecutor:
    """One job after another in this process."""

    def map(
        self,
        fn: Callable[[J, Any], R],
        jobs: Sequence[J],
        context: Any = None,
        tick: Callable[[], None] | None = None,
    ) -> list[R]:
        out = []
        for job in jobs:
            out.append(fn(job, context))
            if tick:
                tick()
        return out


def _call(fn: Callable[[Any, Any], Any], job: Any, context: Any) -> Any:
    return fn(job, context)


class RayExecutor:
    """Each job a Ray task (one CPU each), retried when its worker dies.

    ``address``: None starts a local Ray instance, ``"auto"`` or ``HOST:PORT`` joins a cluster
    (see :func:`adapark.distributed.connect`). ``tick`` counts finished tasks.
    """

    def __init__(self, address: str | None = None, num_cpus: int | None = None) -> None:
        self._ray = connect(address, num_cpus)
        self._task = self._ray.remote(num_cpus=1, max_retries=MAX_RETRIES)(_call)

    def map(
        self,
        fn: Callable[[J, Any], R],
        jobs: Sequence[J],
        context: Any = None,
        tick: Callable[[], None] | None = None,
    ) -> list[R]:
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
