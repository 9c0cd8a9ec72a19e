"""``adapark train --sweep FILE``: the stable-baselines3 trainer over a grid of seeds or
hyperparameters, each point a Ray Tune trial, and a table of the trials' evaluation success.

A sweep file (JSON, or TOML with a ``.toml`` suffix) holds:

``config``
    a training config file (``training/*.json``), relative to the sweep file; optional.
``overrides``
    :class:`adapark.train.TrainConfig` fields set on every trial; optional.
``grid``
    field -> list of values; the trials are their Cartesian product, in order. A dotted name
    sets one entry of a dict field (``"hyperparams.learning_rate"``).
``cpus_per_trial``
    CPUs Ray reserves for each trial (default 1).
``out_dir``
    where the trials' runs and the table go (default ``runs/sweep``).

Each trial trains into ``out_dir/trial-NNN`` and reports its last and best evaluation success;
``out_dir/sweep.csv``, ``sweep.md`` and ``sweep.json`` list the trials in grid order.
"""

from __future__ import annotations

import csv
import dataclasses
import itertools
import json
from pathlib import Path
from typing import Any

from adapark._adapark import InvalidConfigError
from adapark._files import read_table
from adapark.distributed.cluster import connect

#: Fields of a sweep file.
FIELDS = ("config", "overrides", "grid", "cpus_per_trial", "out_dir")

#: Columns of the table after the grid's own.
RESULT_COLUMNS = (
    "timesteps",
    "success_rate",
    "best_success_rate",
    "mean_return",
    "wall_time_s",
)


@dataclasses.dataclass
class Sweep:
    """A parsed sweep file: the trials' configs, in grid order."""

    path: Path
    grid: dict[str, list[Any]]
    trials: list[tuple[dict[str, Any], Any]]
    cpus_per_trial: float
    out_dir: Path


def _apply(config: Any, name: str, value: Any, where: str) -> Any:
    field, _, key = name.partition(".")
    known = {f.name for f in dataclasses.fields(config)}
    if field not in known:
        raise InvalidConfigError(f"{where}: grid: unknown field {field!r}; known: {sorted(known)}")
    if key:
        current = getattr(config, field)
        if not isinstance(current, dict):
            raise InvalidConfigError(f"{where}: grid: {field!r} is not a table, so {name!r} is")
        value = {**current, key: value}
    return dataclasses.replace(config, **{field: value})


def load_sweep(path: str | Path) -> Sweep:
    """Parses and checks a sweep file; every trial's config is validated before any runs."""
    from adapark.train.config import load_config

    p = Path(path)
    data = read_table(p, "sweep file")
    where = f"sweep file {str(p)!r}"
    unknown = sorted(set(data) - set(FIELDS))
    if unknown:
        raise InvalidConfigError(f"{where}: unknown fields {unknown}; known: {list(FIELDS)}")
    grid = data.get("grid")
    if not isinstance(grid, dict) or not grid:
        raise InvalidConfigError(f"{where}: grid must be a non-empty table of lists")
    for name, values in grid.items():
        if not isinstance(values, list) or not values:
            raise InvalidConfigError(f"{where}: grid: {name!r} must be a non-empty list")
    overrides = data.get("overrides", {})
    if not isinstance(overrides, dict):
        raise InvalidConfigError(f"{where}: overrides must be a table/object")
    cpus = data.get("cpus_per_trial", 1)
    if isinstance(cpus, bool) or not isinstance(cpus, int | float) or not cpus > 0:
        raise InvalidConfigError(f"{where}: cpus_per_trial must be > 0, got {cpus!r}")
    out_dir = Path(data.get("out_dir", "runs/sweep"))
    config_path = data.get("config")
    if config_path is not None:
        config_path = p.parent / str(config_path)
    try:
        base = load_config(config_path, overrides)
    except InvalidConfigError as e:
        raise InvalidConfigError(f"{where}: {e}") from None
    trials = []
    names = list(grid)
    for i, values in enumerate(itertools.product(*(grid[n] for n in names))):
        params = dict(zip(names, values, strict=True))
        config = base
        for name, value in params.items():
            config = _apply(config, name, value, where)
        config = dataclasses.replace(
            config, out_dir=str((out_dir / f"trial-{i:03d}").resolve()), progress_bar=False
        )
        try:
            config.validate()
        except InvalidConfigError as e:
            raise InvalidConfigError(f"{where}: trial {i} {params}: {e}") from None
        trials.append((params, config))
    return Sweep(p, grid, trials, float(cpus), out_dir)


def _trial(params: dict[str, Any]) -> None:
    """One Tune trial (its param space is ``{"spec": {"index", "config"}}``): trains the
    config and reports the evaluation success."""
    from ray import tune

    from adapark.train.config import TrainConfig
    from adapark.train.loop import train

    config = TrainConfig(**params["spec"]["config"])
    prov = train(config)
    curve = prov.get("curve") or []
    last = curve[-1] if curve else {}
    tune.report(
        {
            "timesteps": prov["timesteps"],
            "success_rate": last.get("success_rate", float("nan")),
            "best_success_rate": max((c["success_rate"] for c in curve), default=float("nan")),
            "mean_return": last.get("mean_return", float("nan")),
            "wall_time_s": prov["wall_time_s"],
        }
    )


def run_sweep(path: str | Path, address: str | None = None) -> list[dict[str, Any]]:
    """Runs every trial of the sweep file as a Ray Tune trial; returns the table's rows (grid
    order) after writing ``sweep.csv``, ``sweep.md`` and ``sweep.json`` into its ``out_dir``."""
    sweep = load_sweep(path)
    connect(address)
    from ray import tune

    specs = [{"index": i, "config": c.to_dict()} for i, (_, c) in enumerate(sweep.trials)]
    sweep.out_dir.mkdir(parents=True, exist_ok=True)
    tuner = tune.Tuner(
        tune.with_resources(_trial, {"cpu": sweep.cpus_per_trial}),
        param_space={"spec": tune.grid_search(specs)},
        tune_config=tune.TuneConfig(reuse_actors=False),
        run_config=tune.RunConfig(
            name="tune",
            storage_path=str(sweep.out_dir.resolve()),
            verbose=0,
        ),
    )
    results = tuner.fit()
    by_index: dict[int, dict[str, Any]] = {}
    for r in results:
        if r.error is not None:
            raise InvalidConfigError(f"sweep trial {r.config['spec']['index']} failed: {r.error}")
        by_index[int(r.config["spec"]["index"])] = dict(r.metrics or {})
    rows = []
    for i, (params, _) in enumerate(sweep.trials):
        m = by_index.get(i, {})
        rows.append({"trial": i, **params, **{k: m.get(k) for k in RESULT_COLUMNS}})
    write_table(sweep.out_dir, list(sweep.grid), rows)
    return rows


def write_table(out: Path, params: list[str], rows: list[dict[str, Any]]) -> None:
    """``sweep.csv``, ``sweep.md`` and ``sweep.json`` of the trials."""
    columns = ["trial", *params, *RESULT_COLUMNS]
    with (out / "sweep.csv").open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns)
        w.writeheader()
        w.writerows(rows)

    def cell(v: Any) -> str:
        if isinstance(v, float):
            return f"{v:.3f}"
        return "" if v is None else str(v)

    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(cell(r.get(c)) for c in columns) + " |" for r in rows]
    (out / "sweep.md").write_text("\n".join(lines) + "\n")
    (out / "sweep.json").write_text(json.dumps({"columns": columns, "rows": rows}, indent=2))
