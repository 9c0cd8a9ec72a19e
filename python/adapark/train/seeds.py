"""``adapark train --seeds``: one recipe over several seeds, judged as ``adapark bench`` judges.

Each seed trains the config with ``seed`` set and its files in ``OUT/seedS/NAME_seedS.*``
(``OUT`` the config's ``out_dir``): one after another, in parallel processes (``jobs``) or as
Ray tasks. Then one ``adapark bench`` run (:func:`adapark.train.evaluate.success_rates`) puts
every seed on the validation suite and the suites reported (the built-in ``held-out`` and
``docs/suites/unseen.json`` by default); the seed with the best validation rate (the lowest
seed of a tie) is kept as ``OUT/NAME.*``, the files a single run writes. The table (each seed,
the mean and the spread, min-max and standard deviation over the seeds) goes to
``OUT/seeds.json`` and ``OUT/seeds.md`` and is printed. The validation suite chooses; never
report a model on it (it is in the table to show the choice).
"""

from __future__ import annotations

import dataclasses
import json
import os
import shutil
import statistics
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context
from pathlib import Path
from typing import Any

from adapark._adapark import InvalidConfigError
from adapark.train.config import TrainConfig
from adapark.train.evaluate import success_rates

#: Most seeds one ``--seeds`` may name (each is a whole training run).
MAX_SEEDS = 1000

#: Files of a run that the kept seed's are copied to (``NAME`` + suffix).
RUN_FILES = (".zip", ".vecnormalize.pkl", ".json", ".curve.csv")


def parse_seeds(text: str, flag: str = "--seeds") -> list[int]:
    """``"0-4"`` -> [0, 1, 2, 3, 4], ``"0,2,5"`` -> [0, 2, 5], and both mixed (``"0-2,7"``);
    an ``InvalidConfigError`` naming ``flag`` for anything else (empty, a descending range,
    a negative seed, a repeated seed, not a number, more than :data:`MAX_SEEDS` seeds)."""

    def bad(why: str) -> InvalidConfigError:
        return InvalidConfigError(
            f"{flag} must be seeds >= 0 as FIRST-LAST or a comma-separated list "
            f"(e.g. 0-4 or 0,2,5), got {text!r}: {why}"
        )

    parts = [p.strip() for p in text.split(",")]
    if not text.strip() or any(not p for p in parts):
        raise bad("an empty seed")
    seeds: list[int] = []
    for part in parts:
        if part.startswith("-"):
            raise bad(f"{part!r} is negative")
        lo, dash, hi = part.partition("-")
        if not lo.strip().isdigit() or (dash and not hi.strip().isdigit()):
            raise bad(f"{part!r} is not a seed or a range of seeds")
        first, last = int(lo), int(hi) if dash else int(lo)
        if last < first:
            raise bad(f"the range {part!r} runs backwards")
        if len(seeds) + last - first + 1 > MAX_SEEDS:
            raise bad(f"more than {MAX_SEEDS} seeds")
        seeds.extend(range(first, last + 1))
    seen: set[int] = set()
    for s in seeds:
        if s in seen:
            raise bad(f"seed {s} is given twice")
        seen.add(s)
    return seeds


def seed_config(config: TrainConfig, seed: int) -> TrainConfig:
    """``config`` for one seed: ``seed`` set, named ``NAME_seedS``, in ``OUT/seedS`` (an
    absolute path: a Ray worker need not share this process's working directory)."""
    return dataclasses.replace(
        config,
        seed=seed,
        name=f"{config.name}_seed{seed}",
        out_dir=str(Path(config.out_dir).resolve() / f"seed{seed}"),
        progress_bar=False,
    )


def _train_seed(config: dict[str, Any], command: Sequence[str] | None) -> dict[str, Any]:
    """One seed's training (in a worker process or Ray task): its provenance."""
    import torch

    from adapark.train.loop import train

    torch.set_num_threads(config["torch_threads"])
    return train(TrainConfig(**config), command=command)


class ProcessExecutor:
    """``map(fn, jobs, context)`` of :mod:`adapark.distributed.executor` on ``workers`` local
    processes (spawned: torch and the native env's thread pool do not survive a fork)."""

    def __init__(self, workers: int) -> None:
        self.workers = workers

    def map(self, fn: Callable[[Any, Any], Any], jobs: Sequence[Any], context: Any = None) -> list:
        with ProcessPoolExecutor(self.workers, mp_context=get_context("spawn")) as pool:
            return list(pool.map(fn, jobs, [context] * len(jobs)))


def default_jobs(seeds: int, torch_threads: int) -> int:
    """Seeds trained at once by default: one per ``torch_threads`` cores, at most ``seeds``."""
    return max(1, min(seeds, (os.cpu_count() or 1) // max(1, torch_threads)))


def run_seeds(
    config: TrainConfig,
    seeds: Sequence[int],
    *,
    validation: str,
    suites: Sequence[str] = ("held-out",),
    suite_files: Sequence[str] = (),
    jobs: int = 1,
    ray_address: str | None = None,
    command: Sequence[str] | None = None,
    log: Callable[[str], None] | None = None,
) -> dict[str, Any]:
    """Trains ``config`` with every seed, benches them, keeps the seed best on
    ``validation``; returns the table written to ``OUT/seeds.json`` (see the module docs).
    ``ray_address``: run the seeds as Ray tasks (``"local"``: a new local instance)."""
    config.validate()
    if not seeds:
        raise InvalidConfigError("--seeds names no seed")
    out = Path(config.out_dir)
    configs = [seed_config(config, s) for s in seeds]
    payload = [c.to_dict() for c in configs]
    executor: Any
    if ray_address is not None:
        from adapark.distributed import RayExecutor

        executor = RayExecutor(None if ray_address == "local" else ray_address)
        where = "as Ray tasks"
    elif jobs > 1 and len(seeds) > 1:
        executor = ProcessExecutor(min(jobs, len(seeds)))
        where = f"in {executor.workers} processes"
    else:
        executor = None
        where = "one after another"
    if log:
        log(f"training seeds {', '.join(map(str, seeds))} {where}")
    if executor is None:
        records = [_train_seed(p, command) for p in payload]
    else:
        records = executor.map(_train_seed, payload, command)
    models = {c.name: str(Path(c.out_dir) / f"{c.name}.zip") for c in configs}
    if log:
        log("benching the seeds")
    rates = success_rates(
        models,
        suites=suites,
        suite_files=[validation, *suite_files],
        out_dir=out / "bench",
    )
    from adapark.bench.suite_file import read_suite_file

    validation_name = read_suite_file(validation).name
    reported = [s for s in dict.fromkeys(k for r in rates.values() for k in r)]
    rows = []
    for seed, c, record in zip(seeds, configs, records, strict=True):
        rows.append(
            {
                "seed": seed,
                "model": models[c.name],
                "wall_time_s": record["wall_time_s"],
                "timesteps_per_s": record["timesteps_per_s"],
                **{suite: rates[c.name].get(suite) for suite in reported},
            }
        )
    best = max(rows, key=lambda r: (r[validation_name]["parked"], -r["seed"]))
    kept = configs[seeds.index(best["seed"])]
    for suffix in RUN_FILES:
        src = Path(kept.out_dir) / f"{kept.name}{suffix}"
        if src.is_file():
            shutil.copyfile(src, out / f"{config.name}{suffix}")
    summary = {}
    for suite in reported:
        values = [100 * r[suite]["parked"] for r in rows if r[suite] is not None]
        summary[suite] = {
            "mean": statistics.fmean(values),
            "min": min(values),
            "max": max(values),
            "std": statistics.stdev(values) if len(values) > 1 else 0.0,
        }
    table = {
        "format": "adapark-seeds/1",
        "name": config.name,
        "command": " ".join(command) if command else None,
        "config": config.to_dict(),
        "seeds": list(seeds),
        "validation": validation_name,
        "suites": reported,
        "rows": rows,
        "summary": summary,
        "kept": {"seed": best["seed"], "model": str(out / f"{config.name}.zip")},
    }
    (out / "seeds.json").write_text(json.dumps(table, indent=2) + "\n")
    (out / "seeds.md").write_text(markdown(table) + "\n")
    return table


def markdown(table: dict[str, Any]) -> str:
    """The seeds' table: parked % [95 % interval] per suite, then the mean and spread."""
    suites = table["suites"]
    head = "| seed | wall s | " + " | ".join(f"{s} %" for s in suites) + " |"
    lines = [head, "|---:|---:|" + "---:|" * len(suites)]
    for r in table["rows"]:
        cells = []
        for s in suites:
            v = r[s]
            cells.append(
                "-"
                if v is None
                else f"{100 * v['parked']:.1f} [{100 * v['ci95'][0]:.0f}-{100 * v['ci95'][1]:.0f}]"
            )
        mark = " (kept)" if r["seed"] == table["kept"]["seed"] else ""
        lines.append(f"| {r['seed']}{mark} | {r['wall_time_s']:,.0f} | " + " | ".join(cells) + " |")
    summary = table["summary"]
    lines.append("| mean | | " + " | ".join(f"{summary[s]['mean']:.1f}" for s in suites) + " |")
    lines.append(
        "| spread: min-max (sd) | | "
        + " | ".join(
            f"{summary[s]['min']:.1f}-{summary[s]['max']:.1f} ({summary[s]['std']:.1f})"
            for s in suites
        )
        + " |"
    )
    lines.append("")
    lines.append(
        f"kept: seed {table['kept']['seed']} (best on {table['validation']}, which chooses and "
        f"reports nothing) as {table['kept']['model']}"
    )
    return "\n".join(lines)
