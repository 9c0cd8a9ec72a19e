"""The episodes of a bench run: the built-in suites (:mod:`adapark.bench.suites`) and the
suite files (:mod:`adapark.bench.suite_file`) as groups of one native batch each."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from adapark import _adapark
from adapark._adapark import InvalidConfigError
from adapark._config import TRAIN_GENERATOR
from adapark._sizes import random_sizes
from adapark.bench.suite_file import read_suite_file
from adapark.bench.suites import (
    HELD_OUT_GENERATOR,
    HELD_OUT_SEED0,
    HELD_OUT_SIZES,
    RANDOM_SEED0,
    RANDOM_SIZES,
    SUITES,
    Group,
    presets,
    size_class,
)

if TYPE_CHECKING:
    from adapark.bench.config import BenchConfig

__all__ = ["build_suites"]


def build_suites(config: BenchConfig) -> list[Group]:
    """The groups of episodes of ``config.suites``, then of ``config.suite_files``."""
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
