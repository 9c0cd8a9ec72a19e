"""``adapark bench`` on the command line (``adapark.bench.cli``)."""

import json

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
