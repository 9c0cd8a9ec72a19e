"""``adapark.bench.suites``: which episodes run."""

import pytest
from adapark import InvalidConfigError
from adapark.bench import BenchConfig, suites


def small(**kw):
    base = {"episodes": 2, "random_vehicles": 3, "tuning_episodes": 1, "progress": False}
    base.update(kw)
    return BenchConfig(**base)


def test_suites_cover_presets_directions_and_disjoint_seeds():
    groups = suites.build_suites(small())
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
        suites.build_suites(small(suites=("nope",)))


def test_random_sizes_are_seeded_rounded_and_in_range():
    (l_lo, l_hi), (w_lo, w_hi) = suites.HELD_OUT_SIZES
    sizes = suites.random_sizes(50, suites.HELD_OUT_SIZES, seed=3)
    assert sizes == suites.random_sizes(50, suites.HELD_OUT_SIZES, seed=3)
    assert sizes != suites.random_sizes(50, suites.HELD_OUT_SIZES, seed=4)
    for length, width in sizes:
        assert l_lo <= length <= l_hi and w_lo <= width <= w_hi
        assert round(length, 3) == length and round(width, 3) == width


def test_size_classes_and_row_order():
    assert [suites.size_class(x) for x in (3.9, 4.2, 5.0, 5.4, 120.0)] == [
        "L < 4.2 m",
        "L 4.2-4.8 m",
        "L 4.8-5.4 m",
        "L >= 5.4 m",
        "L >= 5.4 m",
    ]
    labels = ["all", "L >= 5.4 m", "van", "L < 4.2 m", "city"]
    assert sorted(labels, key=suites.vehicle_order) == [
        "city",
        "van",
        "L < 4.2 m",
        "L >= 5.4 m",
        "all",
    ]
