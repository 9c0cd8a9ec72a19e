"""The report of ``adapark bench``: Markdown, CSV and JSON tables and the terminal summary."""

from __future__ import annotations

import csv
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from adapark.bench.episodes import METRIC_FIELDS
from adapark.bench.planners import ORACLE
from adapark.bench.statistics import OUTCOMES
from adapark.bench.suites import SIZE_CLASSES

#: How the oracle's row is shown in the tables.
ORACLE_LABEL = "oracle (upper bound)"

TABLE_COLUMNS = (
    ("suite", "suite"),
    ("vehicle", "vehicle"),
    ("planner", "planner"),
    ("n", "n"),
    ("parked", "parked % [95% CI]"),
    ("collision", "collision %"),
    ("timeout", "timeout %"),
    ("min_clearance_m", "min clearance m"),
    ("path_length_m", "path m"),
    ("time_to_park_s", "time to park s"),
    ("final_position_error_m", "pose error m"),
    ("steering_effort_rad", "steering rad"),
)


def _cell(row: dict[str, Any], key: str) -> str:
    v = row[key]
    if key == "planner" and v == ORACLE:
        return ORACLE_LABEL
    if key == "parked":
        lo, hi = row["parked_ci95"]
        return f"{100 * v:.1f} [{100 * lo:.0f}-{100 * hi:.0f}]"
    if key in ("collision", "timeout"):
        return f"{100 * v:.1f}"
    if v is None:
        return "-"
    if isinstance(v, float):
        return f"{v:.2f}"
    return str(v)


def markdown_table(rows: Sequence[dict[str, Any]], suite: str | None = None) -> str:
    """The rows (of one suite, if given) as a Markdown table."""
    picked = [r for r in rows if suite is None or r["suite"] == suite]
    head = "| " + " | ".join(h for _, h in TABLE_COLUMNS) + " |"
    sep = "|" + "|".join("---" for _ in TABLE_COLUMNS) + "|"
    body = ["| " + " | ".join(_cell(r, k) for k, _ in TABLE_COLUMNS) + " |" for r in picked]
    return "\n".join([head, sep, *body])


def summary_table(rows: Sequence[dict[str, Any]]) -> str:
    """Success rate (%) of each planner per suite (all vehicles) and on the largest ones."""
    suites = _suites(rows)
    planners = list(dict.fromkeys(r["planner"] for r in rows))
    big = ("pickup", "van", SIZE_CLASSES[-1][2])
    cols = [(s, "all") for s in suites] + [
        (s, v)
        for s in suites
        for v in big
        if any(r["suite"] == s and r["vehicle"] == v for r in rows)
    ]
    index = {(r["suite"], r["planner"], r["vehicle"]): r for r in rows}
    head = "| planner | " + " | ".join(f"{s} · {v}" for s, v in cols) + " |"
    sep = "|---|" + "|".join("---" for _ in cols) + "|"
    lines = [head, sep]
    for p in planners:
        cells = []
        for s, v in cols:
            r = index.get((s, p, v))
            cells.append(_cell(r, "parked") if r else "-")
        lines.append(f"| {ORACLE_LABEL if p == ORACLE else p} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _suites(rows: Sequence[dict[str, Any]]) -> list[str]:
    """The suites of ``rows``, in their order."""
    return list(dict.fromkeys(r["suite"] for r in rows))


def headroom_table(headroom: Sequence[dict[str, Any]]) -> str:
    """The oracle's headroom over the best heuristic per suite and vehicle class (Markdown)."""
    lines = [
        "| suite | vehicle | n | oracle % | best heuristic | % | headroom (points) "
        "| best learned | % | share of the headroom |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for h in headroom:
        learned = (
            f"{h['best_learned']} | {100 * h['best_learned_parked']:.1f}"
            if h["best_learned"]
            else "- | -"
        )
        share = f"{100 * h['captured']:.0f} %" if h["captured"] is not None else "-"
        lines.append(
            f"| {h['suite']} | {h['vehicle']} | {h['n']} | {100 * h['oracle']:.1f} "
            f"| {h['best_heuristic']} | {100 * h['best_heuristic_parked']:.1f} "
            f"| {100 * h['headroom']:+.1f} | {learned} | {share} |"
        )
    return "\n".join(lines)


def tuning_notes(tuning: dict[str, Any] | None) -> list[str]:
    """One paragraph per tuned heuristic: what was tuned, on what, and the result."""
    parts = []
    t = (tuning or {}).get("tuned-eta")
    if t:
        sweep = ", ".join(f"{float(e):g}: {100 * r:.1f} %" for e, r in t["success_by_eta"].items())
        per = ", ".join(f"{v} {e:g}" for v, e in t["eta_by_vehicle"].items())
        parts.append(
            f"tuned-eta: the best η per preset of a sweep on {t['episodes']} tuning "
            f"episodes (m²: {per}; sizes between presets take the η of the nearest length). "
            f"Success over all presets by η: {sweep}."
        )
    t = (tuning or {}).get("tuned-adaptive")
    if t:
        per = "; ".join(
            f"{v} K {'/'.join(f'{k:g}' for k in s[:3])} η {s[3]:g}"
            for v, s in t["setting_by_vehicle"].items()
        )
        parts.append(
            f"tuned-adaptive: initial K1..K3 and η per preset, by a {t['optimiser']}, "
            f"{t['budget_settings_per_preset']} settings per preset on "
            f"{t['episodes_per_setting']} tuning episodes each ({per}; sizes between presets "
            "take the setting of the nearest length)."
        )
    return parts


def write_episodes_csv(path: Path, episodes: Sequence[dict[str, Any]]) -> None:
    if not episodes:
        path.write_text("")
        return
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(episodes[0]))
        w.writeheader()
        w.writerows(episodes)


def write_outputs(out: Path, report: dict[str, Any]) -> None:
    """``bench.json``, ``bench.csv`` and ``bench.md`` in ``out``."""
    (out / "bench.json").write_text(json.dumps(report, indent=1) + "\n")
    rows = report["rows"]
    fields = ["suite", "planner", "vehicle", "n"]
    for o in OUTCOMES:
        fields += [o, f"{o}_ci95_lo", f"{o}_ci95_hi"]
    fields += ["time_to_park_s", *METRIC_FIELDS]
    with (out / "bench.csv").open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in rows:
            flat = {k: r.get(k) for k in fields if k in r}
            for o in OUTCOMES:
                flat[f"{o}_ci95_lo"], flat[f"{o}_ci95_hi"] = r[f"{o}_ci95"]
            w.writerow(flat)
    (out / "bench.md").write_text(markdown_report(report))


def markdown_report(report: dict[str, Any]) -> str:
    """The report as Markdown: summary, η sweep, one table per suite, the plots."""
    parts = ["# adapark bench", ""]
    parts += [f"{report['episodes']} episodes in {report['wall_time_s']} s.", ""]
    for note in [*report["skipped"], *report.get("notes", [])]:
        parts.append(f"- {note}")
    parts += ["## Success rate (%, 95% Wilson interval)", "", summary_table(report["rows"]), ""]
    for note in tuning_notes(report["tuning"]):
        parts += [note, ""]
    if report.get("oracle"):
        pool = next(p for p in report["planners"] if p["name"] == ORACLE)["chooses_from"]
        parts += [
            "## Headroom: the oracle against the best heuristic",
            "",
            f"The {ORACLE_LABEL} row takes, per episode and in hindsight, the best of "
            f"{len(pool)} settings ({', '.join(pool)}): parked first, then the shortest time "
            "to park. It is an upper bound that no policy can be expected to reach. Headroom: "
            "the oracle's success rate less the best heuristic's in the same cell; share: "
            "how much of it the best learned planner takes.",
            "",
            headroom_table(report["oracle"]["headroom"]),
            "",
        ]
    for suite in _suites(report["rows"]):
        parts += [f"## Suite `{suite}`", "", markdown_table(report["rows"], suite), ""]
    for name in report.get("plots", []):
        parts += [f"![{name}]({name})", ""]
    return "\n".join(parts)


def terminal_table(report: dict[str, Any]) -> str:
    """What ``adapark bench`` prints: the summary and where the files went."""
    lines = [summary_table(report["rows"]), ""]
    tuning = report["tuning"] or {}
    if "tuned-eta" in tuning:
        per = ", ".join(f"{v} {e:g}" for v, e in tuning["tuned-eta"]["eta_by_vehicle"].items())
        lines.append(f"tuned-eta η per preset (m²): {per}")
    if "tuned-adaptive" in tuning:
        per = "; ".join(
            f"{v} {'/'.join(f'{x:g}' for x in s[:4])}"
            for v, s in tuning["tuned-adaptive"]["setting_by_vehicle"].items()
        )
        lines.append(f"tuned-adaptive K1/K2/K3/η per preset: {per}")
    if report.get("oracle"):
        for h in report["oracle"]["headroom"]:
            if h["vehicle"] == "all":
                lines.append(
                    f"headroom {h['suite']}: {ORACLE_LABEL} {100 * h['oracle']:.1f} % − "
                    f"{h['best_heuristic']} {100 * h['best_heuristic_parked']:.1f} % = "
                    f"{100 * h['headroom']:+.1f} points"
                )
    for note in [*report["skipped"], *report.get("notes", [])]:
        lines.append(note)
    lines.append(
        f"{report['episodes']} episodes in {report['wall_time_s']} s; "
        f"tables in {report['config']['out_dir']}/bench.md, .csv, .json"
    )
    return "\n".join(lines)
