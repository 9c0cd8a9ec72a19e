"""The η sweep behind ``tuned-adaptive``: the best η per preset on tuning seeds.

Chosen by success rate on tuning seeds of the randomised suite (never the evaluation seeds),
so that the heuristic gets its best chance.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from adapark._adapark import DEFAULT_ETA
from adapark.bench.config import BenchConfig
from adapark.bench.jobs import Job, PortablePlanner, make_jobs, run_job
from adapark.bench.suites import TUNING_SEED0, Group, presets

if TYPE_CHECKING:
    from adapark.distributed import Executor

#: η of the sweep behind ``tuned-adaptive``, m² (multiples of DEFAULT_ETA, and 0).
ETA_SWEEP = tuple(round(f * DEFAULT_ETA, 6) for f in (0.0, 0.25, 0.5, 1.0, 2.0, 3.0, 5.0))


def tuning_groups(config: BenchConfig) -> list[Group]:
    """The sweep's episodes: ``tuning_episodes`` tuning seeds per preset and direction."""
    from adapark._config import TRAIN_GENERATOR

    names = presets()
    return [
        Group(
            "tuning",
            dict(TRAIN_GENERATOR),
            "random",
            rev,
            tuple(v for v in names for _ in range(config.tuning_episodes)),
            tuple(v for v in names for _ in range(config.tuning_episodes)),
            tuple(TUNING_SEED0 + s for _ in names for s in range(config.tuning_episodes)),
        )
        for rev in (False, True)
    ]


def tuning_jobs(config: BenchConfig) -> tuple[list[Job], list[PortablePlanner]]:
    """The sweep's jobs, and its planners (the adaptive planner with each η of the sweep)."""
    planners = [PortablePlanner("sweep", "adaptive", eta) for eta in ETA_SWEEP]
    return make_jobs(tuning_groups(config), [False] * len(planners), config.sensor_noise), planners


def tune_eta(
    config: BenchConfig,
    tick: Callable[[], None] | None = None,
    *,
    executor: Executor | None = None,
) -> dict[str, Any]:
    """Success rate of each η of :data:`ETA_SWEEP` on tuning seeds; the best η. The jobs of
    :func:`tuning_jobs` run on ``executor`` (default: this process); ``tick`` is called once
    per finished job."""
    if executor is None:
        from adapark.distributed.executor import LocalExecutor

        executor = LocalExecutor()
    names = presets()
    jobs, planners = tuning_jobs(config)
    groups = tuning_groups(config)
    results = executor.map(run_job, jobs, planners, tick)
    per_eta: dict[float, dict[str, list[int]]] = {e: {v: [0, 0] for v in names} for e in ETA_SWEEP}
    for job, (outcomes, _) in zip(jobs, results, strict=True):
        counts = per_eta[ETA_SWEEP[job.planner]]
        for lane, o in zip(job.lanes, outcomes, strict=True):
            v = job.group.vehicles[lane]
            counts[v][0] += o == "parked"
            counts[v][1] += 1

    def best(rate: Callable[[float], float]) -> float:
        # Ties go to the η nearest the paper's.
        return max(ETA_SWEEP, key=lambda e: (rate(e), -abs(e - DEFAULT_ETA)))

    def overall(e: float) -> float:
        return sum(c[0] for c in per_eta[e].values()) / sum(c[1] for c in per_eta[e].values())

    return {
        "eta_m2": best(overall),
        "eta_by_vehicle": {
            v: best(lambda e, v=v: per_eta[e][v][0] / per_eta[e][v][1]) for v in names
        },
        "success_by_eta": {str(e): overall(e) for e in ETA_SWEEP},
        "success_by_vehicle_and_eta": {
            v: {str(e): per_eta[e][v][0] / per_eta[e][v][1] for e in ETA_SWEEP} for v in names
        },
        "episodes": sum(len(g.seeds) for g in groups),
    }
