"""The ``adapark bench`` job: the η sweep, every planner on every group, the report; and
its progress bar."""

from __future__ import annotations

import json
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from adapark import _adapark
from adapark.bench.config import BenchConfig
from adapark.bench.episodes import episode_rows
from adapark.bench.jobs import Job, PortablePlanner, make_jobs, run_job
from adapark.bench.planners import Planner, resolve_planners
from adapark.bench.plots import write_plots
from adapark.bench.report import write_episodes_csv, write_outputs
from adapark.bench.statistics import aggregate
from adapark.bench.suites import SUITES, Group, build_suites, vehicle_order
from adapark.bench.tuning import tune_eta, tuning_jobs
from adapark.distributed.executor import Executor, LocalExecutor


def run(
    config: BenchConfig,
    log: Callable[[str], None] | None = None,
    executor: Executor | None = None,
) -> dict[str, Any]:
    """Runs the benchmark; returns the report (also written to ``config.out_dir``).

    The episodes run as :mod:`adapark.bench.jobs` on ``executor``: this process by default, or
    a :class:`adapark.distributed.RayExecutor`; the report is the same either way.
    """
    started = time.perf_counter()
    if executor is None:
        executor = LocalExecutor()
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
        bar.reset(total=len(tuning_jobs(config)[0]), desc="η sweep")
        tuning = tune_eta(config, bar.tick, executor=executor)
    planners, notes = resolve_planners(config, tuning)
    for note in notes:
        if log:
            log(note)
    jobs = make_jobs(groups, [p.learned for p in planners], config.sensor_noise)
    portable = [PortablePlanner.of(p) for p in planners]
    bar.reset(total=len(jobs), desc="episodes")
    results = executor.map(run_job, jobs, portable, bar.tick)
    bar.close()
    episodes = _gather(jobs, results, planners)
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


def _gather(
    jobs: Sequence[Job],
    results: Sequence[tuple[list[str], list[dict[str, Any]]]],
    planners: Sequence[Planner],
) -> list[dict[str, Any]]:
    """Episode rows of every (planner, group), lanes in order, from the jobs' results."""
    by_key: dict[tuple[int, int], tuple[list[str], list[dict[str, Any]]]] = {}
    groups: dict[int, Group] = {}
    for job, (outcomes, metrics) in zip(jobs, results, strict=True):
        key = (job.planner, id(job.group))
        groups[id(job.group)] = job.group
        o, m = by_key.setdefault(key, ([], []))
        o.extend(outcomes)
        m.extend(metrics)
    rows: list[dict[str, Any]] = []
    for (p, gid), (outcomes, metrics) in by_key.items():
        rows.extend(episode_rows(groups[gid], planners[p], outcomes, metrics))
    return rows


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
