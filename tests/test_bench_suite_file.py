"""``adapark.bench.suite_file``: suites of one's own from JSON or TOML files."""

import json
from pathlib import Path

import pytest
from adapark import InvalidConfigError, bench
from adapark.bench import suite_file
from adapark.cli import main

ROOT = Path(__file__).resolve().parents[1]
UNSEEN = ROOT / "docs" / "suites" / "unseen.json"
VALIDATION = ROOT / "docs" / "suites" / "validation.json"

SMALL = {
    "name": "mine",
    "generator": {"obstacle_count": [2, 3], "corridor_width_m": 2.9},
    "seeds": [7, 8],
    "vehicles": [
        "i20",
        [5.6, 2.1],
        {"length_m": [4.0, 5.0], "width_m": [1.7, 1.9], "count": 3, "seed": 1},
    ],
    "directions": ["reverse"],
}


def write(tmp_path, data, name="suite.json"):
    path = tmp_path / name
    path.write_text(json.dumps(data))
    return path


def test_groups_lanes_labels_and_seeds(tmp_path):
    suite = suite_file.read_suite_file(write(tmp_path, SMALL))
    assert suite.name == "mine"
    (group,) = suite.groups
    assert group.suite == "mine" and group.reverse and group.scenario == SMALL["generator"]
    # Presets and [L, W] run every seed; each random size once, seeds in turn.
    assert group.vehicles[:4] == ("i20", "i20", (5.6, 2.1), (5.6, 2.1))
    assert group.seeds == (7, 8, 7, 8, 7, 8, 7)
    assert group.labels[:4] == ("i20", "i20", "5.6x2.1 m", "5.6x2.1 m")
    sizes = bench.random_sizes(3, ((4.0, 5.0), (1.7, 1.9)), 1)
    assert group.vehicles[4:] == tuple(sizes)
    assert group.labels[4:] == tuple(bench.size_class(lw[0]) for lw in sizes)


def test_toml_is_the_same_suite(tmp_path):
    toml = """
name = "mine"
seeds = [7, 8]
vehicles = ["i20", [5.6, 2.1], {length_m = [4.0, 5.0], width_m = [1.7, 1.9], count = 3, seed = 1}]
directions = ["reverse"]
[generator]
obstacle_count = [2, 3]
corridor_width_m = 2.9
"""
    path = tmp_path / "suite.toml"
    path.write_text(toml)
    assert (
        suite_file.read_suite_file(path).groups
        == suite_file.read_suite_file(write(tmp_path, SMALL)).groups
    )


def test_defaults_name_from_the_file_every_preset_both_directions(tmp_path):
    suite = suite_file.read_suite_file(
        write(tmp_path, {"seeds": {"start": 10, "count": 2}}, "x.json")
    )
    assert suite.name == "x"
    assert [g.reverse for g in suite.groups] == [False, True]
    assert set(suite.groups[0].vehicles) == set(bench.presets())
    assert set(suite.groups[0].seeds) == {10, 11}


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"obstacles": 3}, "`obstacles` is unknown"),
        ({"version": 2}, "`version`"),
        ({"name": "held-out"}, "`name`"),
        ({"name": "../x"}, "`name`"),
        ({"generator": {"obstacle_cnt": [1, 2]}}, "obstacle_cnt"),
        ({"generator": {"obstacle_count": [3, 1]}}, "generator.obstacle_count"),
        ({"generator": {"corridor_width_m": "wide"}}, "`generator`"),
        ({"seeds": None}, "`seeds` is missing"),
        ({"seeds": [1, "2"]}, "`seeds[1]`"),
        ({"seeds": [1, 1]}, "`seeds` has repeats"),
        ({"seeds": {"start": 0, "count": 0}}, "`seeds.count`"),
        ({"seeds": {"start": 0, "n": 3}}, "`seeds.n`"),
        ({"seeds": [bench.TUNING_SEED0 + 3]}, "tuning seed"),
        ({"vehicles": ["i20", "tractor"]}, "`vehicles[1]`"),
        ({"vehicles": [[5.0, 9.0]]}, "`vehicles[0]`"),
        ({"vehicles": ["i20", "i20"]}, "`vehicles[1]` repeats"),
        (
            {"vehicles": [{"length_m": [4, 5], "width_m": [1.7, 1.9], "count": 2}]},
            "vehicles[0].seed",
        ),
        (
            {"vehicles": [{"length_m": [5, 4], "width_m": [1.7, 1.9], "count": 2, "seed": 0}]},
            "vehicles[0].length_m",
        ),
        (
            {
                "vehicles": [
                    {"length_m": [4, 5], "width_m": [1.7, 1.9], "count": 2, "seed": 0, "n": 1}
                ]
            },
            "vehicles[0].n",
        ),
        ({"directions": ["sideways"]}, "`directions`"),
    ],
)
def test_errors_name_the_file_and_the_field(tmp_path, change, field):
    data = {**SMALL, **change}
    data = {k: v for k, v in data.items() if v is not None}
    path = write(tmp_path, data)
    with pytest.raises(InvalidConfigError) as e:
        suite_file.read_suite_file(path)
    assert str(path) in str(e.value) and field in str(e.value)


def test_the_shipped_unseen_suite_loads_and_is_no_tuning_or_training_distribution():
    from adapark._config import TRAIN_GENERATOR

    suite = suite_file.read_suite_file(UNSEEN)
    assert suite.name == "unseen"
    assert suite.spec["generator"] not in (TRAIN_GENERATOR, bench.HELD_OUT_GENERATOR)
    seeds = {s for g in suite.groups for s in g.seeds}
    others = {s for g in bench.build_suites(bench.BenchConfig()) for s in g.seeds}
    assert not seeds & others


def test_the_validation_suite_is_the_training_world_on_seeds_no_suite_uses():
    from adapark._config import TRAIN_GENERATOR
    from adapark.train.config import TrainConfig

    suite = suite_file.read_suite_file(VALIDATION)
    assert suite.name == "validation"
    assert suite.spec["generator"] == TRAIN_GENERATOR
    seeds = {s for g in suite.groups for s in g.seeds}
    unseen = {s for g in suite_file.read_suite_file(UNSEEN).groups for s in g.seeds}
    others = {s for g in bench.build_suites(bench.BenchConfig()) for s in g.seeds}
    assert not seeds & (others | unseen)
    # Nor the seeds from eval_seed on, where the evaluations during training start.
    eval_seed = TrainConfig().eval_seed
    assert not seeds & set(range(eval_seed, eval_seed + TrainConfig().n_eval_episodes))
    assert sum(len(g.seeds) for g in suite.groups) == 2 * (7 * 50 + 100)


def test_two_suites_of_one_name_are_an_error(tmp_path):
    path = write(tmp_path, SMALL)
    with pytest.raises(InvalidConfigError, match="`name`"):
        bench.build_suites(bench.BenchConfig(suites=(), suite_files=(str(path), str(path))))


def test_cli_runs_a_suite_file_as_a_suite_of_the_report(tmp_path, capsys):
    path = write(tmp_path, SMALL)
    args = ["bench", "--planners", "static,oracle", "--suites", "none", "--suite-file", str(path)]
    args += ["--out", str(tmp_path / "out"), "--no-plots", "--no-progress", "--json"]
    assert main(args) == 0
    report = json.loads(capsys.readouterr().out)
    assert {r["suite"] for r in report["rows"]} == {"mine"}
    assert report["episodes"] == 2 * 7
    assert report["suite_files"][0]["name"] == "mine"
    md = (tmp_path / "out" / "bench.md").read_text()
    assert "## Suite `mine`" in md and "oracle (upper bound)" in md
    bad = write(tmp_path, {**SMALL, "seeds": [1, -2]}, "bad.json")
    assert main(["bench", "--suite-file", str(bad), "--out", str(tmp_path / "o2")]) == 2
    assert "`seeds[1]`" in capsys.readouterr().err


#: A user's own car by its data sheet (the fields left out from the nearest preset).
OWN_CAR = {
    "wheelbase_m": 2.8,
    "front_overhang_m": 0.96,
    "rear_overhang_m": 0.929,
    "width_m": 1.942,
    "max_steer_rad": 0.75,
}


def test_vehicles_given_by_their_fields(tmp_path):
    named = {"length_m": 4.5, "width_m": 1.8, "name": "mine"}
    data = {**SMALL, "vehicles": ["i20", OWN_CAR, named]}
    (group,) = suite_file.read_suite_file(write(tmp_path, data)).groups
    assert group.labels == (
        "i20",
        "i20",
        "custom-4.689x1.942",
        "custom-4.689x1.942",
        "mine",
        "mine",
    )
    assert json.loads(group.vehicles[2]) == OWN_CAR and json.loads(group.vehicles[4]) == named
    # (A TOML inline table is one line.)
    toml = (
        'seeds = [7, 8]\nvehicles = ["i20", '
        "{wheelbase_m = 2.8, front_overhang_m = 0.96, rear_overhang_m = 0.929, width_m = 1.942, "
        'max_steer_rad = 0.75}, {length_m = 4.5, width_m = 1.8, name = "mine"}]\n'
        'directions = ["reverse"]\n'
        "[generator]\nobstacle_count = [2, 3]\ncorridor_width_m = 2.9\n"
    )
    path = tmp_path / "mine.toml"
    path.write_text(toml)
    assert suite_file.read_suite_file(path).groups == (group,)


@pytest.mark.parametrize(
    ("vehicles", "field"),
    [
        (
            [{"width_m": 1.9}],
            "`vehicles[0]` is not a vehicle: invalid vehicle: length_m is missing",
        ),
        (
            [{"length_m": 4.5}],
            "`vehicles[0]` is not a vehicle: invalid vehicle: width_m is missing",
        ),
        ([{"length_m": 4.5, "width_m": 1.8, "colour": 1}], "colour is not a vehicle field"),
        ([{"length_m": 4.5, "width_m": "wide"}], "width_m must be a number"),
        ([{**OWN_CAR, "max_steer_rad": 2.0}], "max_steer_rad must be between"),
        ([{"length_m": 4.5, "width_m": 1.8, "name": "golf"}], "`vehicles[0].name`"),
        ([OWN_CAR, dict(reversed(list(OWN_CAR.items())))], "`vehicles[1]` repeats"),
        (
            [
                {"length_m": 4.5, "width_m": 1.8, "name": "a"},
                {"length_m": 4.6, "width_m": 1.8, "name": "a"},
            ],
            "`vehicles[1]` has the label 'a'",
        ),
        ([{"length_m": [4, 5], "width_m": 1.8}], "`vehicles[0].width_m` must be [lo, hi]"),
        # A named car may not take a size class's label, before or after the range.
        (
            [
                {"length_m": [4.3, 4.7], "width_m": [1.7, 1.9], "count": 2, "seed": 1},
                {"length_m": 4.5, "width_m": 1.8, "name": "L 4.2-4.8 m"},
            ],
            "`vehicles[1]` has the label 'L 4.2-4.8 m'",
        ),
        (
            [
                {"length_m": 4.5, "width_m": 1.8, "name": "L 4.2-4.8 m"},
                {"length_m": [4.3, 4.7], "width_m": [1.7, 1.9], "count": 2, "seed": 1},
            ],
            "`vehicles[1]` draws sizes labelled 'L 4.2-4.8 m'",
        ),
    ],
)
def test_bad_vehicle_fields_name_the_entry_and_the_field(tmp_path, vehicles, field):
    path = write(tmp_path, {**SMALL, "vehicles": vehicles})
    with pytest.raises(InvalidConfigError) as e:
        suite_file.read_suite_file(path)
    assert str(path) in str(e.value) and field in str(e.value)


def test_a_bench_of_an_own_car_labels_its_rows(tmp_path, capsys):
    data = {"name": "own", "seeds": [7], "vehicles": [OWN_CAR], "directions": ["forward"]}
    path = write(tmp_path, data)
    args = ["bench", "--planners", "static", "--suites", "none", "--suite-file", str(path)]
    args += ["--out", str(tmp_path / "out"), "--no-plots", "--no-progress", "--json"]
    assert main(args) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["episodes"] == 1
    assert {r["vehicle"] for r in report["rows"]} >= {"custom-4.689x1.942"}
    episodes = (tmp_path / "out").glob("*episodes*")
    text = "".join(p.read_text() for p in episodes if p.is_file())
    assert "custom-4.689x1.942" in text and "wheelbase_m" not in text
