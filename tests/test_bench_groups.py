"""``adapark.bench.groups``: the episodes of a run, built from the suites."""

import pytest
from adapark import InvalidConfigError
from adapark.bench import BenchConfig, suites
from adapark.bench.groups import build_suites


def small(**kw):
    base = {"episodes": 2, "random_vehicles": 3, "tuning_episodes": 1, "progress": False}
    base.update(kw)
    return BenchConfig(**base)


def test_suites_cover_presets_directions_and_disjoint_seeds():
    groups = build_suites(small())
    presets = set(suites.presets())
    paper = [g for g in groups if g.suite == "paper"]
    assert {g.reverse for g in paper} == {False, True}
    assert all(set(g.vehicles) == presets for g in paper)
    rand = [g for g in groups if g.suite == "random"]
    held = [g for g in groups if g.suite == "held-out"]
    assert all(presets <= {v for v in g.vehicles if isinstance(v, str)} for g in rand)
    # The held-out suite has no preset and no seed of the random suite.
    assert all(all(isinstance(v, tuple) for v in g.vehicles) for g in held)
    assert not {s for g in rand for s in g.seeds} & {s for g in held for s in g.seeds}
    assert all(len(g.seeds) == len(g.vehicles) == len(g.labels) for g in groups)


def test_unknown_suite_is_an_error():
    with pytest.raises(InvalidConfigError, match="unknown suite"):
        build_suites(small(suites=("nope",)))
