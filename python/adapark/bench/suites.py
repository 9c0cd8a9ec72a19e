"""The suites of ``adapark bench`` as data: which episodes (scenario, direction, vehicle, seed)
run; :mod:`adapark.bench.groups` builds them.

``paper``: the embedded scenarios, forward and reverse, every preset; ``random``: generated
scenarios from ``adapark._config.TRAIN_GENERATOR``, fixed seeds, every preset plus random
sizes from the training range; ``held-out``: a generator and vehicle sizes not used in
training (:data:`HELD_OUT_GENERATOR`, :data:`HELD_OUT_SIZES`).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any

from adapark import _adapark
from adapark._sizes import random_sizes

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


def vehicle_order(label: str) -> tuple[int, int]:
    """Sort key of a row's vehicle label: presets in order, then size classes."""
    names = presets()
    if label in names:
        return (0, names.index(label))
    classes = [c[2] for c in SIZE_CLASSES]
    if label in classes:
        return (1, classes.index(label))
    return (2, 0)
