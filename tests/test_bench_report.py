"""``adapark.bench.report``: the Markdown, CSV and terminal tables."""

import csv

from adapark.bench import report


def row(suite, planner, vehicle, parked, time_to_park=None):
    r = {"suite": suite, "planner": planner, "vehicle": vehicle, "n": 10}
    r.update(parked=parked, collision=1 - parked, timeout=0.0)
    for o in ("parked", "collision", "timeout"):
        r[f"{o}_ci95"] = [0.1, 0.9]
    r["time_to_park_s"] = time_to_park
    for f in report.METRIC_FIELDS:
        r[f] = 1.25
    return r


ROWS = [
    row("paper", "static", "all", 0.5, 12.0),
    row("paper", "static", "van", 0.25),
    row("random", "static", "all", 1.0, 3.0),
    row("paper", "learned", "all", 0.75, 10.5),
]


def test_markdown_table_cells():
    lines = report.markdown_table(ROWS, "paper").splitlines()
    assert lines[0].startswith("| suite | vehicle | planner | n | parked % [95% CI] |")
    assert lines[2] == (
        "| paper | all | static | 10 | 50.0 [10-90] | 50.0 | 0.0 | 1.25 | 1.25 | 12.00 | 1.25 "
        "| 1.25 |"
    )
    assert "| - |" in lines[3], "no time to park is a dash"
    assert len(lines) == 2 + 3


def test_summary_table_has_a_column_per_suite_and_large_vehicle():
    lines = report.summary_table(ROWS).splitlines()
    assert lines[0] == "| planner | paper · all | random · all | paper · van |"
    assert lines[2] == "| static | 50.0 [10-90] | 100.0 [10-90] | 25.0 [10-90] |"
    assert lines[3] == "| learned | 75.0 [10-90] | - | - |"


def test_write_outputs_csv_splits_the_intervals(tmp_path):
    rep = {
        "rows": ROWS,
        "episodes": 40,
        "wall_time_s": 1.0,
        "skipped": ["x: skipped"],
        "tuning": None,
        "config": {"out_dir": str(tmp_path)},
    }
    report.write_outputs(tmp_path, rep)
    with (tmp_path / "bench.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == len(ROWS)
    assert rows[0]["parked_ci95_lo"] == "0.1" and rows[0]["parked_ci95_hi"] == "0.9"
    md = (tmp_path / "bench.md").read_text()
    assert md.startswith("# adapark bench\n\n40 episodes in 1.0 s.") and "- x: skipped" in md
    assert "## Suite `paper`" in md and "## Suite `random`" in md
    assert "x: skipped" in report.terminal_table(rep)
