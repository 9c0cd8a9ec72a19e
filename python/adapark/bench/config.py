"""What ``adapark bench`` runs: :class:`BenchConfig`."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from adapark.bench.planners import DEFAULT_PLANNERS
from adapark.bench.suites import SUITES


@dataclass
class BenchConfig:
    """What ``adapark bench`` runs; the defaults are the embedded-defaults job."""

    planners: tuple[str, ...] = DEFAULT_PLANNERS
    suites: tuple[str, ...] = SUITES
    #: Suite files (:mod:`adapark.bench.suite_file`), run after ``suites``.
    suite_files: tuple[str, ...] = ()
    #: Seeds per preset vehicle and direction in the ``random`` suite.
    episodes: int = 50
    #: Random vehicle sizes per direction in the randomised suites (one seed each).
    random_vehicles: int = 100
    #: Tuning seeds per preset and direction of the tuned heuristics.
    tuning_episodes: int = 100
    #: Seed of the random vehicle sizes.
    seed: int = 0
    sensor_noise: float = 0.0
    out_dir: str = "bench-results"
    plots: bool = True
    progress: bool = True
    extra: dict[str, str] = field(default_factory=dict)

    @classmethod
    def quick(cls, **kw: Any) -> BenchConfig:
        base = {"episodes": 6, "random_vehicles": 12, "tuning_episodes": 10}
        base.update(kw)
        return cls(**base)
