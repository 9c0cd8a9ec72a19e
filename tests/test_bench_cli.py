"""``adapark bench`` on the command line (``adapark.bench.cli``)."""

import json

import pytest
from adapark import bench
from adapark.cli import main


def test_bad_counts_and_missing_models_are_errors(tmp_path, capsys):
    assert main(["bench", "--episodes", "0", "--out", str(tmp_path)]) == 2
    assert "--episodes must be >= 1" in capsys.readouterr().err
    assert main(["bench", "--tuning-episodes", "0", "--out", str(tmp_path)]) == 2
    assert "--tuning-episodes must be >= 1" in capsys.readouterr().err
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


@pytest.mark.parametrize(
    ("planner", "kind", "stem", "parking"),
    [
        ("learned-delta-k", "delta_k", "learned_delta_k_sizes", "reactive"),
        ("rl-steer", "steer", "rl_steer_ppo", "reactive"),
        ("learned-delta-k-planned", "delta_k", "learned_delta_k_planned_sizes_notime", "planned"),
    ],
)
def test_shipped_delta_k_and_steer_models_round_trip_through_planners(
    planner, kind, stem, parking, tmp_path, capsys
):
    """The shipped ΔK and steer models are bench planners by name, described by their own
    training record, and their rows repeat bit for bit (on the controller they were trained
    with: no note)."""
    from adapark import policy

    path = policy.shipped_model(planner)
    if path is None:
        pytest.skip(f"no {planner} model ships in this checkout")
    args = [
        "bench",
        "--planners",
        f"static,{planner}",
        "--suites",
        "held-out",
        "--random-vehicles",
        "2",
        "--parking",
        parking,
        "--no-plots",
        "--no-progress",
        "--json",
    ]
    reports = []
    for run in ("a", "b"):
        assert main([*args, "--out", str(tmp_path / run)]) == 0
        reports.append(json.loads(capsys.readouterr().out))
    report = reports[0]
    assert report["skipped"] == [] and report["notes"] == []
    (learned,) = [p for p in report["planners"] if p["name"] == planner]
    assert learned["kind"] == kind and learned["model"].endswith(f"{stem}.zip")
    meta = json.loads(path.with_suffix(".json").read_text())
    assert learned["trained"]["timesteps"] == meta["timesteps"] > 0
    assert learned["trained"]["command"] == meta["command"]
    rows = [r for r in report["rows"] if r["planner"] == planner]
    assert rows and all(r["suite"] == "held-out" for r in rows)
    assert report["episodes"] == 2 * 2 * 2  # planners × directions × random sizes
    assert rows == [r for r in reports[1]["rows"] if r["planner"] == planner]


def test_planned_bench_notes_the_models_trained_on_the_reactive_controller(tmp_path, capsys):
    """``--parking planned`` with the shipped ΔK model (trained with the reactive controller)
    says so; the steering policy runs no parking controller, so nothing is said of it."""
    from adapark import policy

    if policy.shipped_model("learned-delta-k") is None or policy.shipped_model("rl-steer") is None:
        pytest.skip("the shipped ΔK and steer models are not in this checkout")
    args = ["bench", "--planners", "learned-delta-k,rl-steer", "--suites", "held-out"]
    args += ["--random-vehicles", "1", "--parking", "planned", "--no-plots", "--no-progress"]
    assert main([*args, "--out", str(tmp_path), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["config"]["parking"] == "planned"
    assert report["notes"] == [
        "learned-delta-k was trained with the reactive parking controller and runs here with "
        "the planned one"
    ]
    with pytest.raises(SystemExit) as bad:
        main(["bench", "--parking", "valet", "--out", str(tmp_path)])
    assert bad.value.code == 2
    assert "--parking: invalid choice: 'valet'" in capsys.readouterr().err
