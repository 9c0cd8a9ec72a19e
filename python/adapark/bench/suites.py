"""The suites of ``adapark bench``: which episodes (scenario, direction, vehicle, seed) run.

``paper``: the embedded scenarios, forward and reverse, every preset; ``random``: generated
scenarios from ``adapark._config.TRAIN_GENERATOR``, fixed seeds, every preset plus random
sizes from the training range; ``held-out``: a generator and vehicle sizes not used in
training (:data:`HELD_OUT_GENERATOR`, :data:`HELD_OUT_SIZES`).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from adapark import _adapark
from adapark._adapark import InvalidConfigError
from adapark._sizes import random_sizes

if TYPE_CHECKING:
    from adapark.bench.config import BenchConfig

__all__ = [
    "HELD_OUT_GENERATOR",
    "HELD_OUT_SEED0",
    "HELD_OUT_SIZES",
    "RANDOM_SEED0",
    "RANDOM_SIZES",
    "SIZE_CLASSES",
    "SUITES",
    "TUNING_SEED0",
    "TUNING_SEED_SPAN",
    "Group",
    "build_suites",
    "preset_lengths",
    "presets",
    "random_sizes",
    "size_class",
    "vehicle_order",
]

SUITES = ("paper", "random", "held-out")


#: Generator of the held-out suite: more and longer obstacles, a narrower free corridor
#: (2.8 m instead of 3 m) and a wider start band than the training generator (GeneratorConfig
#: fields).
HELD_OUT_GENERATOR: dict[str, Any] = {
    "obstacle_count": [2, 3],
    "obstacle_length_m": [0.6, 1.5],
    "corridor_width_m": 2.8,
    "start_y_offset_m": [-0.4, 0.4],
}

#: Vehicle sizes of the random part of the ``random`` suite (the training range) and of the
#: held-out suite (sizes between and beyond the presets), ``(L range, W range)`` in metres.
RANDOM_SIZES = ((3.5, 5.95), (1.6, 2.25))
HELD_OUT_SIZES = ((3.4, 6.2), (1.55, 2.3))

#: Size classes of random vehicles, by body length (metres).
SIZE_CLASSES = (
    (0.0, 4.2, "L < 4.2 m"),
    (4.2, 4.8, "L 4.2-4.8 m"),
    (4.8, 5.4, "L 4.8-5.4 m"),
    (5.4, 99.0, "L >= 5.4 m"),
)

#: Seed offsets of the suites and of the tuned heuristics' tuning episodes (disjoint ranges;
#: suite files may not use the tuning range).
RANDOM_SEED0 = 0
HELD_OUT_SEED0 = 2_000_000
TUNING_SEED0 = 5_000_000
#: Seeds from TUNING_SEED0 on, this many, are reserved for tuning.
TUNING_SEED_SPAN = 1_000_000


@dataclass(frozen=True)
class Group:
    """Episodes that share a scenario argument and a direction (one native batch)."""

    suite: str
    scenario: Any
    scenario_label: str
    reverse: bool
    vehicles: tuple[Any, ...]
    labels: tuple[str, ...]
    seeds: tuple[int, ...]


@functools.cache
def preset_lengths() -> dict[str, float]:
    """Body length (metres) of every preset, in the presets' order (read once)."""
    return {v["name"]: v["length_m"] for v in _adapark.vehicle_presets()}


def presets() -> list[str]:
    return list(preset_lengths())


def size_class(length_m: float) -> str:
    for lo, hi, label in SIZE_CLASSES:
        if lo <= length_m < hi:
            return label
    return SIZE_CLASSES[-1][2]


def build_suites(config: BenchConfig) -> list[Group]:
    """The groups of episodes of ``config.suites``, then of ``config.suite_files``."""
    from adapark._config import TRAIN_GENERATOR
    from adapark.bench.suite_file import read_suite_file

    names = presets()
    groups: list[Group] = []
    for suite in config.suites:
        if suite not in SUITES:
            raise InvalidConfigError(f"unknown suite {suite!r}; use {SUITES}")
        for reverse in (False, True):
            if suite == "paper":
                for scenario in _adapark.scenario_names():
                    groups.append(
                        Group(
                            suite,
                            scenario,
                            scenario,
                            reverse,
                            tuple(names),
                            tuple(names),
                            (0,) * len(names),
                        )
                    )
                continue
            generator, seed0, sizes, size_seed = (
                (TRAIN_GENERATOR, RANDOM_SEED0, RANDOM_SIZES, config.seed)
                if suite == "random"
                else (HELD_OUT_GENERATOR, HELD_OUT_SEED0, HELD_OUT_SIZES, config.seed + 1)
            )
            vehicles: list[Any] = []
            labels: list[str] = []
            seeds: list[int] = []
            if suite == "random":
                for v in names:
                    for s in range(config.episodes):
                        vehicles.append(v)
                        labels.append(v)
                        seeds.append(seed0 + s)
            for i, lw in enumerate(random_sizes(config.random_vehicles, sizes, size_seed)):
                vehicles.append(lw)
                labels.append(size_class(lw[0]))
                seeds.append(seed0 + 100_000 + i)
            groups.append(
                Group(
                    suite,
                    dict(generator),
                    "random" if suite == "random" else "held-out",
                    reverse,
                    tuple(vehicles),
                    tuple(labels),
                    tuple(seeds),
                )
            )
    names_seen = set(config.suites)
    for path in config.suite_files:
        suite = read_suite_file(path)
        if suite.name in names_seen:
            raise InvalidConfigError(
                f"suite file {path!r}: field `name`: {suite.name!r} names another suite too"
            )
        names_seen.add(suite.name)
        groups.extend(suite.groups)
    return groups


def vehicle_order(label: str) -> tuple[int, int]:
    """Sort key of a row's vehicle label: presets in order, then size classes."""
    names = presets()
    if label in names:
        return (0, names.index(label))
    classes = [c[2] for c in SIZE_CLASSES]
    if label in classes:
        return (1, classes.index(label))
    return (2, 0)
