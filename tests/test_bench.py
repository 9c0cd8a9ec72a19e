"""``adapark bench``: suites, planners, statistics, outputs."""

import json
from typing import ClassVar

import numpy as np
import pytest
from adapark import DEFAULT_ETA, InvalidConfigError, bench
from adapark.cli import main

PNG = b"\x89PNG\r\n\x1a\n"


def small(**kw):
    base = {"episodes": 2, "random_vehicles": 3, "tuning_episodes": 1, "progress": False}
    base.update(kw)
    return bench.BenchConfig(**base)


def test_wilson_interval_known_values():
    lo, hi = bench.wilson(5, 10)
    assert lo == pytest.approx(0.2366, abs=1e-4) and hi == pytest.approx(0.7634, abs=1e-4)
    assert bench.wilson(0, 10)[0] == 0.0 and bench.wilson(10, 10)[1] == 1.0
    assert bench.wilson(0, 0) == (0.0, 0.0)


def test_suites_cover_presets_directions_and_disjoint_seeds():
    groups = bench.build_suites(small())
    presets = set(bench.presets())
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


#: An η near the paper's that float32 actions carry exactly (2^-9 m²).
EXACT_ETA = 2.0**-9


class ConstantEta:
    """A stand-in for a learned policy: η = EXACT_ETA every step."""

    kind = "eta"
    action_mode = "eta"
    env_kwargs: ClassVar[dict] = {}
    provenance: ClassVar[dict] = {}
    action_low = np.zeros(3, dtype=np.float32)
    action_high = np.full(3, 5 * DEFAULT_ETA, dtype=np.float32)

    def predict(self, obs, deterministic=True):
        return np.full((len(obs), 3), EXACT_ETA, dtype=np.float32), None


def test_stepped_constant_eta_policy_is_the_adaptive_planner_bit_for_bit():
    """The Python stepping loop of learned planners adds nothing: with a constant η every
    step it gives the episodes run_to_end gives the adaptive planner with that η."""
    groups = [g for g in bench.build_suites(small(suites=("random",)))]
    for g in groups:
        o1, m1, _ = bench.run_group(g, bench.Planner("paper", "adaptive", EXACT_ETA))
        o2, m2, _ = bench.run_group(g, bench.Planner("const", policy=ConstantEta()))
        assert o1 == o2
        assert m1 == m2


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
    assert saved["tuning"]["eta_m2"] in bench.ETA_SWEEP
    again = bench.run(
        small(
            planners=planners,
            suites=("paper", "held-out"),
            plots=False,
            out_dir=str(tmp_path / "b"),
        )
    )
    assert again["rows"] == report["rows"]


def test_bad_planner_suite_and_counts_are_errors(tmp_path, capsys):
    with pytest.raises(InvalidConfigError, match="unknown planner"):
        bench.run(small(planners=("nonsense",), plots=False, out_dir=str(tmp_path)))
    with pytest.raises(InvalidConfigError, match="unknown suite"):
        bench.build_suites(small(suites=("nope",)))
    assert main(["bench", "--episodes", "0", "--out", str(tmp_path)]) == 2
    assert "--episodes must be >= 1" in capsys.readouterr().err
    assert main(["bench", "--planners", "/no/such/model.zip", "--out", str(tmp_path)]) == 2
    assert "no such file" in capsys.readouterr().err


def test_cli_bench_json(tmp_path, capsys):
    args = [
        "bench",
        "--planners",
        "static,dimension-aware",
        "--suites",
        "paper",
        "--out",
        str(tmp_path),
        "--no-plots",
        "--no-progress",
        "--json",
    ]
    assert main(args) == 0
    report = json.loads(capsys.readouterr().out)
    assert {r["planner"] for r in report["rows"]} == {"static", "dimension-aware"}
    assert report["episodes"] == 2 * 2 * len(bench.presets()) * 5
