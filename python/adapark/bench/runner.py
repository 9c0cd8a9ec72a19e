"""The ``adapark bench`` job: the tuning, every planner (and the oracle's settings) on every
group, the report; and its progress bar."""

from __future__ import annotations

import json
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from adapark import _adapark
from adapark.bench import oracle
from adapark.bench.config import BenchConfig
from adapark.bench.episodes import episode_rows
from adapark.bench.groups import build_suites
from adapark.bench.jobs import Job, PortablePlanner, make_jobs, run_job
from adapark.bench.planners import ORACLE, Planner, resolve_planners
from adapark.bench.plots import write_plots
from adapark.bench.report import write_episodes_csv, write_outputs
from adapark.bench.statistics import aggregate
from adapark.bench.suite_file import read_suite_file
from adapark.bench.suites import Group, vehicle_order
from adapark.bench.tuning import tune_eta, tune_initial_k, tuning_job_count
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
    bar = _progress(config.progress)
    tuning: dict[str, Any] = {}
    if any(p in config.planners for p in ("tuned-eta", "tuned-adaptive")):
        bar.reset(total=tuning_job_count(config, config.planners), desc="tuning")
        if "tuned-eta" in config.planners:
            tuning["tuned-eta"] = tune_eta(config, bar.tick, executor=executor)
        if "tuned-adaptive" in config.planners:
            tuning["tuned-adaptive"] = tune_initial_k(config, bar.tick, executor=executor)
    with_oracle = ORACLE in config.planners
    names = tuple(p for p in config.planners if p != ORACLE)
    planners, notes = resolve_planners(names, tuning, config.extra)
    # Not an error (how a policy transfers is a fair question), but worth saying.
    transfers = [
        f"{p.name} was trained with the reactive parking controller (removed in v0.2.0)"
        for p in planners
        if p.trained_on_reactive
    ]
    for note in notes + transfers:
        if log:
            log(note)
    # The oracle's settings run as hidden planners after the rows: the rows' jobs stay the same.
    grid = oracle.grid_planners() if with_oracle else []
    jobs = make_jobs(groups, [p.learned for p in planners + grid], config.sensor_noise)
    portable = [PortablePlanner.of(p) for p in planners + grid]
    bar.reset(total=len(jobs), desc="episodes")
    results = executor.map(run_job, jobs, portable, bar.tick)
    bar.close()
    heuristics = [p.name for p in planners if not p.learned]
    episodes, oracle_info = _gather(jobs, results, planners, grid)
    dt_s = float(json.loads(_adapark.default_config_json())["dt_s"])
    rows = aggregate(episodes, dt_s)
    # The oracle's row comes last in every cell, wherever it was listed.
    order = {p.name: i for i, p in enumerate(planners)}
    order[ORACLE] = len(order)
    suite_order = list(dict.fromkeys(g.suite for g in groups))
    rows.sort(
        key=lambda r: (
            suite_order.index(r["suite"]),
            vehicle_order(r["vehicle"]),
            order[r["planner"]],
        )
    )
    described = [p.describe() for p in planners]
    if with_oracle:
        described.append(oracle.describe(heuristics + [g.name for g in grid]))
        oracle_info["headroom"] = oracle.headroom(rows, heuristics)
    report = {
        "format": "adapark-bench/1",
        "version": _adapark.__version__,
        "config": {k: v for k, v in vars(config).items() if k not in ("progress",)},
        "suite_files": [read_suite_file(p).spec for p in config.suite_files],
        "planners": described,
        "skipped": notes,
        "notes": transfers,
        "tuning": tuning or None,
        "oracle": oracle_info if with_oracle else None,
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
    grid: Sequence[Planner] = (),
) -> tuple[list[dict[str, Any]], dict[str, Any]]:
    """Episode rows of every (planner, group), lanes in order, from the jobs' results; with a
    ``grid`` (the oracle's settings, numbered after ``planners``), the oracle's rows too, and
    how often it chose each setting and each setting's success rate per suite."""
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
        if p < len(planners):
            rows.extend(episode_rows(groups[gid], planners[p], outcomes, metrics))
    if not grid:
        return rows, {}
    # The oracle chooses among the heuristic rows (in table order), then the grid.
    pool = [i for i, p in enumerate(planners) if not p.learned]
    pool += list(range(len(planners), len(planners) + len(grid)))
    names = [(planners[i] if i < len(planners) else grid[i - len(planners)]).name for i in pool]
    chosen_count = dict.fromkeys(names, 0)
    grid_success: dict[str, dict[str, list[int]]] = {g.name: {} for g in grid}
    oracle_planner = Planner(ORACLE)
    for gid, group in groups.items():
        runs = [by_key[(i, gid)] for i in pool]
        outcomes, metrics, chosen = oracle.choose(runs)
        rows.extend(episode_rows(group, oracle_planner, outcomes, metrics))
        for c in chosen:
            chosen_count[names[c]] += 1
        for g, i in zip(grid, pool[len(pool) - len(grid) :], strict=True):
            counts = grid_success[g.name].setdefault(group.suite, [0, 0])
            counts[0] += sum(o == "parked" for o in by_key[(i, gid)][0])
            counts[1] += len(by_key[(i, gid)][0])
    info = {
        "chosen": chosen_count,
        "grid_success": {
            g: {s: c[0] / c[1] for s, c in per.items()} for g, per in grid_success.items()
        },
    }
    return rows, info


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
