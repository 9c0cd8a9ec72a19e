"""The figures of ``adapark bench`` (needs matplotlib): success by size, trajectories, K
traces and training curves."""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from adapark import _adapark, _config
from adapark.bench.config import BenchConfig
from adapark.bench.episodes import run_group
from adapark.bench.planners import ORACLE, Planner
from adapark.bench.report import ORACLE_LABEL
from adapark.bench.suites import SIZE_CLASSES, Group, preset_lengths

#: Episodes drawn as trajectory figures: scenario, vehicle, reverse.
TRAJECTORY_CASES = (("paper-static", "range-rover", True), ("paper-narrow", "range-rover", False))


def write_plots(
    out: Path,
    report: dict[str, Any],
    planners: Sequence[Planner],
    config: BenchConfig,
    log: Callable[[str], None] | None,
) -> list[str]:
    """The PNG figures (needs matplotlib); returns their file names."""
    try:
        from adapark import plot
    except ImportError:
        if log:
            log("plots need matplotlib: pip install 'adapark[plot]'; skipped")
        return []
    written = []
    # The oracle's line is labelled an upper bound in the figures too.
    rows = [{**r, "planner": ORACLE_LABEL} if r["planner"] == ORACLE else r for r in report["rows"]]
    # Every suite but the paper's (presets only, one seed each): the randomised ones and the
    # suite files.
    for suite in dict.fromkeys(r["suite"] for r in rows if r["suite"] != "paper"):
        if any(r["suite"] == suite and r["vehicle"] in _lengths() for r in rows):
            name = f"success_by_size_{suite}.png"
            plot.plot_success_by_size(rows, suite, out / name, _lengths())
            written.append(name)
    for scenario, vehicle, reverse in TRAJECTORY_CASES:
        traces = []
        for p in planners:
            g = Group("plot", scenario, scenario, reverse, (vehicle,), (vehicle,), (0,))
            outcomes, metrics, batch = run_group(g, p, config.sensor_noise, trace=True)
            traces.append(
                {
                    "planner": p.name,
                    "outcome": outcomes[0],
                    "metrics": metrics[0],
                    "trace": batch.trace(0),
                    # A policy that steers the car itself runs no fuzzy planner: no K to draw.
                    "adapts": not (p.learned and p.policy.action_mode == "steer"),
                }
            )
        world = _adapark.simulate(
            scenario,
            vehicle,
            json.dumps(
                _config.episode_config(
                    planner="static",
                    reverse=reverse,
                    sensor_noise=0.0,
                    record_trace=True,
                    config=None,
                )
            ),
            0,
        )
        tag = f"{scenario}_{vehicle}_{'reverse' if reverse else 'forward'}"
        plot.plot_trajectories(world, traces, out / f"trajectories_{tag}.png")
        plot.plot_k_traces(world, traces, out / f"k_traces_{tag}.png")
        written += [f"trajectories_{tag}.png", f"k_traces_{tag}.png"]
    curves = [(p.name, p.policy.provenance.get("curve", [])) for p in planners if p.learned]
    if any(c for _, c in curves):
        plot.plot_training_curves(curves, out / "training_curves.png")
        written.append("training_curves.png")
    return written


def _lengths() -> dict[str, float]:
    lengths = dict(preset_lengths())
    for lo, hi, label in SIZE_CLASSES:
        lengths[label] = (lo + min(hi, 6.2)) / 2 if lo > 0 else 3.9
    return lengths
