"""``adapark.bench.runner``: the whole job, its files and its determinism."""

import json

import pytest
from adapark import bench

PNG = b"\x89PNG\r\n\x1a\n"


def small(**kw):
    base = {"episodes": 2, "random_vehicles": 3, "tuning_episodes": 1, "progress": False}
    base.update(kw)
    return bench.BenchConfig(**base)


def test_bench_writes_tables_and_plots_and_is_deterministic(tmp_path):
    planners = ("static", "paper-adaptive", "tuned-adaptive")
    cfg = small(planners=planners, suites=("paper", "held-out"), out_dir=str(tmp_path / "a"))
    report = bench.run(cfg)
    out = tmp_path / "a"
    for name in ("bench.json", "bench.csv", "bench.md", "episodes.csv"):
        assert (out / name).stat().st_size > 0
    for name in report["plots"]:
        assert (out / name).read_bytes()[:8] == PNG
    assert any(p.startswith("trajectories_") for p in report["plots"])
    assert any(p.startswith("success_by_size_") for p in report["plots"])
    saved = json.loads((out / "bench.json").read_text())
    assert saved["format"] == "adapark-bench/1"
    assert [p["name"] for p in saved["planners"]] == list(planners)
    row = saved["rows"][0]
    for key in (
        "suite",
        "planner",
        "vehicle",
        "n",
        "parked",
        "parked_ci95",
        "collision",
        "timeout",
        "min_clearance_m",
        "path_length_m",
        "time_to_park_s",
        "final_position_error_m",
        "steering_effort_rad",
    ):
        assert key in row
    for r in saved["rows"]:
        assert r["parked"] + r["collision"] + r["timeout"] == pytest.approx(1.0)
        assert r["parked_ci95"][0] <= r["parked"] <= r["parked_ci95"][1]
    assert set(saved["tuning"]) == {"tuned-adaptive"}
    assert set(saved["tuning"]["tuned-adaptive"]["setting_by_vehicle"]) == set(bench.presets())
    again = bench.run(
        small(
            planners=planners,
            suites=("paper", "held-out"),
            plots=False,
            out_dir=str(tmp_path / "b"),
        )
    )
    assert again["rows"] == report["rows"]


def test_the_default_planners_give_the_same_report_bit_for_bit_on_a_rerun(tmp_path):
    suite = tmp_path / "mine.json"
    suite.write_text(json.dumps({"seeds": [3, 4], "vehicles": ["golf", [5.7, 2.1]]}))

    def once(out):
        cfg = small(
            suites=("held-out",),
            suite_files=(str(suite),),
            plots=False,
            out_dir=str(tmp_path / out),
        )
        assert cfg.planners == bench.DEFAULT_PLANNERS
        report = bench.run(cfg)
        report.pop("wall_time_s")
        report["config"].pop("out_dir")
        return json.dumps(report, sort_keys=True), (tmp_path / out / "episodes.csv").read_bytes()

    first = once("a")
    assert first == once("b")
    report = json.loads(first[0])
    names = {r["planner"] for r in report["rows"]}
    assert {"tuned-eta", "tuned-adaptive", "oracle"} <= names
    assert {r["suite"] for r in report["rows"]} == {"held-out", "mine"}
    assert {h["suite"] for h in report["oracle"]["headroom"]} == {"held-out", "mine"}
