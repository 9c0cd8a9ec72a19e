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


#: The bench's note on a model trained before v0.2.0 with the reactive parking controller.
REACTIVE_NOTE = "{} was trained with the reactive parking controller (removed in v0.2.0)"


@pytest.mark.parametrize(
    ("planner", "kind", "stem", "noted"),
    [
        ("learned-delta-k", "delta_k", "learned_delta_k_sizes", True),
        ("rl-steer", "steer", "rl_steer_ppo", False),
        ("learned-delta-k-planned", "delta_k", "learned_delta_k_planned_sizes_notime", False),
    ],
)
def test_shipped_delta_k_and_steer_models_round_trip_through_planners(
    planner, kind, stem, noted, tmp_path, capsys
):
    """The shipped ΔK and steer models are bench planners by name, described by their own
    training record, and their rows repeat bit for bit; the one trained on the reactive
    controller is noted."""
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
        "--no-plots",
        "--no-progress",
        "--json",
    ]
    reports = []
    for run in ("a", "b"):
        assert main([*args, "--out", str(tmp_path / run)]) == 0
        reports.append(json.loads(capsys.readouterr().out))
    report = reports[0]
    assert report["skipped"] == []
    assert report["notes"] == ([REACTIVE_NOTE.format(planner)] if noted else [])
    (learned,) = [p for p in report["planners"] if p["name"] == planner]
    assert learned["kind"] == kind and learned["model"].endswith(f"{stem}.zip")
    meta = json.loads(path.with_suffix(".json").read_text())
    assert learned["trained"]["timesteps"] == meta["timesteps"] > 0
    assert learned["trained"]["command"] == meta["command"]
    rows = [r for r in report["rows"] if r["planner"] == planner]
    assert rows and all(r["suite"] == "held-out" for r in rows)
    assert report["episodes"] == 2 * 2 * 2  # planners × directions × random sizes
    assert rows == [r for r in reports[1]["rows"] if r["planner"] == planner]


def test_bench_notes_the_models_trained_on_the_reactive_controller(tmp_path, capsys):
    """The models trained before v0.2.0 with the reactive parking controller (their JSON says
    ``"parking": "reactive"`` or names none) run on the planned manoeuvre, the only one: the
    report says so, for those only. The steering policy runs no parking controller, and
    learned-delta-k-planned was trained with the planned one. No ``--parking`` to choose."""
    from adapark import policy

    names = ("learned-eta", "learned-delta-k", "rl-steer", "learned-delta-k-planned")
    if any(policy.shipped_model(n) is None for n in names):
        pytest.skip("the shipped models are not all in this checkout")
    args = ["bench", "--planners", ",".join(names), "--suites", "held-out"]
    args += ["--random-vehicles", "1", "--no-plots", "--no-progress"]
    assert main([*args, "--out", str(tmp_path), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert "parking" not in report["config"]
    assert report["notes"] == [REACTIVE_NOTE.format(n) for n in ("learned-eta", "learned-delta-k")]
    described = {p["name"]: p.get("trained_parking") for p in report["planners"]}
    assert described == dict(zip(names, ("reactive", "reactive", None, None), strict=True))
    assert REACTIVE_NOTE.format("learned-eta") in (tmp_path / "bench.md").read_text()
    with pytest.raises(SystemExit) as bad:
        main(["bench", "--parking", "planned", "--out", str(tmp_path)])
    assert bad.value.code == 2
    assert "unrecognized arguments: --parking planned" in capsys.readouterr().err
