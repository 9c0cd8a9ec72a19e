"""``adapark.bench.oracle``: the per-episode best of a set of settings, and the headroom."""

import csv

import pytest
from adapark import DEFAULT_ETA, bench
from adapark.bench import oracle, tuning


def test_choose_prefers_parked_then_sooner_then_timeout_then_the_first():
    runs = [
        (["collision", "timeout", "parked", "timeout"], [{"steps": 5}] * 4),
        (
            ["timeout", "parked", "parked", "collision"],
            [{"steps": 9}, {"steps": 9}, {"steps": 7}, {"steps": 1}],
        ),
        (
            ["collision", "parked", "parked", "timeout"],
            [{"steps": 2}, {"steps": 8}, {"steps": 5}, {"steps": 3}],
        ),
    ]
    outcomes, metrics, chosen = oracle.choose(runs)
    assert outcomes == ["timeout", "parked", "parked", "timeout"]
    assert chosen == [1, 2, 0, 0]
    assert [m["steps"] for m in metrics] == [9, 8, 5, 5]


def test_the_grid_is_the_issues_18_settings_with_the_paper_s_among_them():
    assert len(tuning.GRID) == 18 == len(oracle.grid_planners())
    assert (1.0, 1.0, 1.0, DEFAULT_ETA, DEFAULT_ETA, DEFAULT_ETA) in tuning.GRID
    assert (1.0, 1.0, 1.0, 0.0, 0.0, 0.0) in tuning.GRID
    g = oracle.grid_planners()[0]
    assert g.setting_for("van") == tuning.GRID[0] and g.setting_for((5.0, 2.0)) == tuning.GRID[0]


def _episodes(path):
    with path.open() as f:
        rows = list(csv.DictReader(f))
    by: dict = {}
    for r in rows:
        key = (r["suite"], r["scenario"], r["direction"], r["vehicle_name"], r["seed"])
        assert key not in by.setdefault(r["planner"], {})
        by[r["planner"]][key] = r
    return by


def test_the_oracle_is_at_least_every_row_it_chooses_from_episode_by_episode(tmp_path):
    config = bench.BenchConfig(
        planners=("static", "paper-adaptive", "tuned-eta", "oracle"),
        suites=("paper", "held-out"),
        random_vehicles=6,
        tuning_episodes=1,
        out_dir=str(tmp_path),
        plots=False,
        progress=False,
    )
    report = bench.run(config)
    by = _episodes(tmp_path / "episodes.csv")
    assert set(by) == {"static", "paper-adaptive", "tuned-eta", "oracle"}
    best = by["oracle"]
    groups = bench.build_suites(config)
    # The grid's settings, run here on their own: the oracle beats or equals each too.
    rows = {p: by[p] for p in ("static", "paper-adaptive", "tuned-eta")}
    for g in oracle.grid_planners():
        rows[g.name] = {}
        for group in groups:
            for e in bench.episode_rows(group, g, *bench.run_group(group, g)[:2]):
                key = (e["suite"], e["scenario"], e["direction"], e["vehicle_name"], str(e["seed"]))
                rows[g.name][key] = {"outcome": e["outcome"], "steps": str(e["steps"])}
    for name, eps in rows.items():
        assert set(eps) == set(best), name
        for key, e in eps.items():
            o = best[key]
            assert oracle.OUTCOME_RANK[o["outcome"]] <= oracle.OUTCOME_RANK[e["outcome"]], (
                name,
                key,
            )
            if e["outcome"] == o["outcome"] == "parked":
                assert int(o["steps"]) <= int(e["steps"]), (name, key)
    # The oracle's choices add up, and its row is labelled an upper bound.
    assert sum(report["oracle"]["chosen"].values()) == len(best)
    (desc,) = [p for p in report["planners"] if p["name"] == "oracle"]
    assert desc["kind"] == "upper bound" and len(desc["chooses_from"]) == 3 + 18
    assert "oracle (upper bound)" in (tmp_path / "bench.md").read_text()
    for h in report["oracle"]["headroom"]:
        cell = [
            r for r in report["rows"] if (r["suite"], r["vehicle"]) == (h["suite"], h["vehicle"])
        ]
        heur = max(r["parked"] for r in cell if r["planner"] != "oracle")
        assert h["headroom"] == pytest.approx(h["oracle"] - heur, abs=1e-6) and h["headroom"] >= 0


def _row(suite, planner, vehicle, parked):
    return {"suite": suite, "planner": planner, "vehicle": vehicle, "n": 10, "parked": parked}


def test_headroom_and_the_learned_share():
    rows = [
        _row("s", "static", "all", 0.5),
        _row("s", "tuned", "all", 0.6),
        _row("s", "learned", "all", 0.7),
        _row("s", "oracle", "all", 0.8),
        _row("s", "static", "van", 0.5),
        _row("s", "oracle", "van", 0.5),
    ]
    (a, v) = oracle.headroom(rows, ["static", "tuned"])
    assert (a["best_heuristic"], a["headroom"], a["best_learned"]) == (
        "tuned",
        pytest.approx(0.2),
        "learned",
    )
    assert a["captured"] == pytest.approx(0.5)
    assert v["headroom"] == 0 and v["captured"] is None and v["best_learned"] is None
    table = bench.report.headroom_table([a, v])
    assert "| s | all | 10 | 80.0 | tuned | 60.0 | +20.0 | learned | 70.0 | 50 % |" in table
