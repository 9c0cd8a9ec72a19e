"""The η sweep behind ``tuned-adaptive``: the best η per preset on tuning seeds.

Chosen by success rate on tuning seeds of the randomised suite (never the evaluation seeds),
so that the heuristic gets its best chance.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from adapark._adapark import DEFAULT_ETA
from adapark.bench.config import BenchConfig
from adapark.bench.episodes import run_group
from adapark.bench.planners import Planner
from adapark.bench.suites import TUNING_SEED0, Group, presets

#: η of the sweep behind ``tuned-adaptive``, m² (multiples of DEFAULT_ETA, and 0).
ETA_SWEEP = tuple(round(f * DEFAULT_ETA, 6) for f in (0.0, 0.25, 0.5, 1.0, 2.0, 3.0, 5.0))


def tune_eta(config: BenchConfig, tick: Callable[[], None] | None = None) -> dict[str, Any]:
    """Success rate of each η of :data:`ETA_SWEEP` on tuning seeds; the best η."""
    from adapark.train import TRAIN_GENERATOR

    names = presets()
    groups = [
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
    per_eta: dict[float, dict[str, list[int]]] = {}
    for eta in ETA_SWEEP:
        counts = {v: [0, 0] for v in names}
        for g in groups:
            outcomes, _, _ = run_group(g, Planner("sweep", "adaptive", eta), config.sensor_noise)
            for v, o in zip(g.vehicles, outcomes, strict=True):
                counts[v][0] += o == "parked"
                counts[v][1] += 1
        per_eta[eta] = counts
        if tick:
            tick()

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
