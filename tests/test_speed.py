"""``adapark speed``: the report's schema (a benchmark, so no timed asserts)."""

import importlib.util
import json

import adapark
import pytest
from adapark import speed
from adapark.cli import main

CONFIGS = [
    ("single", 1),
    ("sync", 16),
    ("sync", 256),
    ("native", 1),
    ("native", 16),
    ("native", 256),
    ("native", 1024),
    ("sb3", 256),
    ("engine", 1),
    ("engine", 1024),
]


def test_speed_json_schema(capsys):
    assert main(["speed", "--seconds", "0.2", "--rounds", "2", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert set(report) >= {
        "machine",
        "workload",
        "seconds",
        "rounds",
        "highway_env",
        "results",
        "ratios",
    }
    assert report["seconds"] == 0.2 and report["rounds"] == 2
    machine = report["machine"]
    assert isinstance(machine["cpu"], str) and machine["logical_cores"] >= 1
    assert report["workload"]["scenario"] == "paper-static"
    assert report["workload"]["action_mode"] == "eta"
    assert report["workload"]["ticks_per_step"] == 1
    seen = [(r["kind"], r["num_envs"]) for r in report["results"]]
    assert seen[: len(CONFIGS)] == CONFIGS
    for r in report["results"]:
        assert set(r) == {
            "name",
            "kind",
            "num_envs",
            "env_steps_per_s",
            "calls",
            "elapsed_s",
            "per_round",
        }
        assert r["env_steps_per_s"] > 0 and r["calls"] >= 2 and r["elapsed_s"] >= 0.4
        assert len(r["per_round"]) == 2
        assert min(r["per_round"]) <= r["env_steps_per_s"] <= max(r["per_round"])
    ratios = report["ratios"]
    assert ratios["native_256_vs_sync_256"] > 0
    assert ratios["engine_1024_vs_sync_256"] > 0 and ratios["native_1024_vs_engine_1024"] > 0
    has_highway = importlib.util.find_spec("highway_env") is not None
    assert (report["highway_env"] is not None) == has_highway
    assert (("highway", 1) in seen) == has_highway
    assert (report["ratios"]["single_vs_highway_env"] is not None) == has_highway


def test_speed_table_names_the_machine_and_ratios():
    results = [
        speed.Measurement("gymnasium.make", "single", 1, 1000.0, 1000, 1.0),
        speed.Measurement("SyncVectorEnv", "sync", 256, 500.0, 2, 1.0),
        speed.Measurement("native make_vec", "native", 256, 50_000.0, 195, 1.0),
    ]
    report = {
        "machine": speed.machine(),
        "seconds": 1.0,
        "highway_env": None,
        "results": [r.__dict__ for r in results],
        "ratios": {
            "native_256_vs_sync_256": 100.0,
            "single_vs_highway_env": None,
            "engine_1024_vs_sync_256": 240.0,
            "native_1024_vs_engine_1024": 0.5,
        },
    }
    text = speed.table(report)
    assert report["machine"]["cpu"] in text
    assert "| native make_vec | 256 | 50,000 |" in text
    assert "100.0×" in text and "highway-env not installed" in text
    assert "240.0×" in text and "50 %" in text


def test_speed_rejects_a_bad_duration(capsys):
    assert main(["speed", "--seconds", "0"]) == 2
    assert "--seconds" in capsys.readouterr().err


def test_speed_rejects_a_bad_round_count(capsys):
    assert main(["speed", "--rounds", "0"]) == 2
    assert "--rounds" in capsys.readouterr().err
    with pytest.raises(adapark.InvalidConfigError, match="rounds"):
        speed.run(0.01, rounds=0)


def test_rounds_merge_into_medians_and_ratios_within_a_round():
    def round_of(native: float, sync: float) -> list[speed.Measurement]:
        return [
            speed.Measurement("native make_vec", "native", 256, native, 10, 1.0),
            speed.Measurement("SyncVectorEnv", "sync", 256, sync, 1, 1.0),
        ]

    rounds = [round_of(100.0, 10.0), round_of(300.0, 10.0), round_of(50.0, 1.0)]
    merged = speed._merged([r[0] for r in rounds])
    assert merged.env_steps_per_s == 100.0 and merged.per_round == [100.0, 300.0, 50.0]
    assert (merged.calls, merged.elapsed_s) == (30, 3.0)
    # Each ratio is taken within its round (10, 30, 50), then the median: not 100 / 10.
    ratios = [speed._ratios(r)["native_256_vs_sync_256"] for r in rounds]
    assert ratios == [10.0, 30.0, 50.0] and speed._median(ratios) == 30.0
    assert speed._ratios(rounds[0])["single_vs_highway_env"] is None
    assert speed._median([1.0, None]) is None


@pytest.mark.parametrize("n", [1, 3])
def test_engine_measurement_counts_ticks_of_whole_episodes(n):
    m = speed.engine(n, 0.01)
    assert (m.kind, m.num_envs) == ("engine", n)
    assert m.calls >= 1 and m.elapsed_s > 0
    # Every lane ran an episode to its end: at least one tick each, at most the time limit.
    ticks = m.env_steps_per_s * m.elapsed_s
    assert n * m.calls <= round(ticks) <= n * m.calls * 2400


@pytest.mark.parametrize("n", [1, 3])
def test_vector_measurement_counts_env_steps(n):
    import gymnasium as gym

    env = gym.make_vec("adapark/Parking-v0", num_envs=n)
    m = speed.vector_env(env, "native", "native", 0.05)
    assert m.num_envs == n
    assert m.env_steps_per_s == pytest.approx(m.calls * n / m.elapsed_s)
