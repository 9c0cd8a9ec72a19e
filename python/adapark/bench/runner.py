"""The ``adapark bench`` job: the η sweep, every planner on every group, the report; and
its progress bar."""

from __future__ import annotations

import json
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from adapark import _adapark
from adapark.bench.config import BenchConfig
from adapark.bench.episodes import episode_rows, run_group
from adapark.bench.planners import resolve_planners
from adapark.bench.plots import write_plots
from adapark.bench.report import write_episodes_csv, write_outputs
from adapark.bench.statistics import aggregate
from adapark.bench.suites import SUITES, build_suites, vehicle_order
from adapark.bench.tuning import ETA_SWEEP, tune_eta


def run(config: BenchConfig, log: Callable[[str], None] | None = None) -> dict[str, Any]:
    """Runs the benchmark; returns the report (also written to ``config.out_dir``)."""
    started = time.perf_counter()
    try:
        import torch

        torch.set_num_threads(1)
    except ImportError:
        pass
    groups = build_suites(config)
    need_tuning = "tuned-adaptive" in config.planners
    bar = _progress(config.progress)
    tuning = None
    if need_tuning:
        bar.reset(total=len(ETA_SWEEP), desc="η sweep")
        tuning = tune_eta(config, bar.tick)
    planners, notes = resolve_planners(config, tuning)
    for note in notes:
        if log:
            log(note)
    episodes: list[dict[str, Any]] = []
    bar.reset(total=len(groups) * len(planners), desc="episodes")
    for planner in planners:
        for g in groups:
            outcomes, metrics, _ = run_group(g, planner, config.sensor_noise)
            episodes.extend(episode_rows(g, planner, outcomes, metrics))
            bar.tick()
    bar.close()
    dt_s = float(json.loads(_adapark.default_config_json())["dt_s"])
    rows = aggregate(episodes, dt_s)
    order = {p.name: i for i, p in enumerate(planners)}
    rows.sort(
        key=lambda r: (SUITES.index(r["suite"]), vehicle_order(r["vehicle"]), order[r["planner"]])
    )
    report = {
        "format": "adapark-bench/1",
        "version": _adapark.__version__,
        "config": {k: v for k, v in vars(config).items() if k not in ("progress",)},
        "planners": [p.describe() for p in planners],
        "skipped": notes,
        "tuning": tuning,
        "episodes": len(episodes),
        "rows": rows,
        "wall_time_s": None,
    }
    out = Path(config.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    write_episodes_csv(out / "episodes.csv", episodes)
    if config.plots:
        report["plots"] = write_plots(out, report, planners, config, log)
    report["wall_time_s"] = round(time.perf_counter() - started, 1)
    write_outputs(out, report)
    return report


class _Bar:
    def __init__(self, enabled: bool) -> None:
        self._bar: Any = None
        self._enabled = enabled and sys.stderr.isatty()

    def reset(self, total: int, desc: str) -> None:
        if not self._enabled:
            return
        from tqdm import tqdm

        if self._bar is not None:
            self._bar.close()
        self._bar = tqdm(total=total, desc=desc, leave=False, file=sys.stderr)

    def tick(self) -> None:
        if self._bar is not None:
            self._bar.update(1)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
            self._bar = None


def _progress(enabled: bool) -> _Bar:
    if enabled:
        try:
            import tqdm  # noqa: F401
        except ImportError:
            enabled = False
    return _Bar(enabled)
