"""``adapark bench``: learned vs heuristic K adaptation over scenarios × vehicles × seeds.

Planners (any can also be a path to an SB3 zip saved by ``adapark train``):

- ``static``: memberships of the Hyundai i20, Ki = 1 (the paper's Fig. 5 baseline);
- ``dimension-aware``: memberships from the car's L and W, Ki = 1;
- ``paper-adaptive``: the paper's algorithm, eq. (12) with ``DEFAULT_ETA``;
- ``tuned-adaptive``: the same with the best η of the sweep :data:`ETA_SWEEP` for each
  preset, chosen by success rate on tuning seeds of the randomised suite (never the
  evaluation seeds; sizes between presets take the η of the preset nearest in length), so
  the heuristic gets its best chance;
- ``learned-eta``, ``learned-initial-k``: the models shipped in ``adapark/models`` (or given);
- ``rl-steer`` and others: a model given as ``NAME=PATH.zip``.

Suites: ``paper`` (the embedded scenarios, forward and reverse, every preset), ``random``
(generated scenarios from :data:`adapark.train.TRAIN_GENERATOR`, fixed seeds, every preset
plus random sizes from the training range) and ``held-out`` (a generator and vehicle sizes not
used in training: :data:`HELD_OUT_GENERATOR`, :data:`HELD_OUT_SIZES`).

Heuristic planners run every episode to its end in Rust (``run_to_end``); learned ones step
the native batch from Python with the policy's ``predict``. Every episode has a fixed seed:
the same command gives the same table, bit for bit.
"""

from __future__ import annotations

import csv
import functools
import json
import math
import sys
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from adapark import _adapark, _config
from adapark._adapark import DEFAULT_ETA, InvalidConfigError

#: Default planners, in table order.
DEFAULT_PLANNERS = (
    "static",
    "dimension-aware",
    "paper-adaptive",
    "tuned-adaptive",
    "learned-eta",
    "learned-initial-k",
)
HEURISTICS: dict[str, tuple[str, float]] = {
    "static": ("static", 0.0),
    "dimension-aware": ("dimension-aware", 0.0),
    "paper-adaptive": ("adaptive", DEFAULT_ETA),
}
SUITES = ("paper", "random", "held-out")

#: η of the sweep behind ``tuned-adaptive``, m² (multiples of DEFAULT_ETA, and 0).
ETA_SWEEP = tuple(round(f * DEFAULT_ETA, 6) for f in (0.0, 0.25, 0.5, 1.0, 2.0, 3.0, 5.0))

#: Generator of the held-out suite: more and longer obstacles, a narrower free corridor
#: (2.8 m instead of 3 m) and a wider start band than the training generator (GeneratorConfig
#: fields).
HELD_OUT_GENERATOR: dict[str, Any] = {
    "obstacle_count": [2, 3],
    "obstacle_length_m": [0.6, 1.5],
    "corridor_width_m": 2.8,
    "start_y_offset_m": [-0.4, 0.4],
}

#: Vehicle sizes of the random part of the ``random`` suite (the training range) and of the
#: held-out suite (sizes between and beyond the presets), ``(L range, W range)`` in metres.
RANDOM_SIZES = ((3.5, 5.95), (1.6, 2.25))
HELD_OUT_SIZES = ((3.4, 6.2), (1.55, 2.3))

#: Size classes of random vehicles, by body length (metres).
SIZE_CLASSES = (
    (0.0, 4.2, "L < 4.2 m"),
    (4.2, 4.8, "L 4.2-4.8 m"),
    (4.8, 5.4, "L 4.8-5.4 m"),
    (5.4, 99.0, "L >= 5.4 m"),
)

#: Seed offsets of the suites and of the η sweep's tuning episodes (disjoint ranges).
RANDOM_SEED0 = 0
HELD_OUT_SEED0 = 2_000_000
TUNING_SEED0 = 5_000_000

METRIC_FIELDS = (
    "min_clearance_m",
    "path_length_m",
    "final_position_error_m",
    "final_heading_error_rad",
    "steering_effort_rad",
)


@dataclass(frozen=True)
class Group:
    """Episodes that share a scenario argument and a direction (one native batch)."""

    suite: str
    scenario: Any
    scenario_label: str
    reverse: bool
    vehicles: tuple[Any, ...]
    labels: tuple[str, ...]
    seeds: tuple[int, ...]


@dataclass
class Planner:
    """A row of the benchmark: a heuristic (variant, η) or a learned policy."""

    name: str
    variant: str = "adaptive"
    eta: float = 0.0
    policy: Any = None
    model_path: str | None = None
    #: η per preset (m²), overriding ``eta``; other sizes take the η of the preset nearest in
    #: length.
    eta_by_vehicle: dict[str, float] | None = None

    @property
    def learned(self) -> bool:
        return self.policy is not None

    def eta_for(self, vehicle: Any) -> float:
        """The η this heuristic uses for ``vehicle`` (a preset name or (L, W))."""
        table = self.eta_by_vehicle
        if not table:
            return self.eta
        if isinstance(vehicle, str) and vehicle in table:
            return table[vehicle]
        length = (
            vehicle[0] if isinstance(vehicle, tuple) else _adapark.vehicle_spec(vehicle)["length_m"]
        )
        lengths = {n: x for n, x in preset_lengths().items() if n in table}
        nearest = min(lengths, key=lambda n: abs(lengths[n] - length))
        return table[nearest]

    def describe(self) -> dict[str, Any]:
        if self.learned:
            prov = self.policy.provenance
            return {
                "name": self.name,
                "kind": self.policy.kind,
                "model": self.model_path,
                "trained": {
                    k: prov.get(k)
                    for k in ("command", "seed", "commit", "timesteps", "wall_time_s")
                },
            }
        if self.eta_by_vehicle:
            return {"name": self.name, "variant": self.variant, "eta_m2": self.eta_by_vehicle}
        return {"name": self.name, "variant": self.variant, "eta_m2": self.eta}


@dataclass
class BenchConfig:
    """What ``adapark bench`` runs; the defaults are the embedded-defaults job."""

    planners: tuple[str, ...] = DEFAULT_PLANNERS
    suites: tuple[str, ...] = SUITES
    #: Seeds per preset vehicle and direction in the ``random`` suite.
    episodes: int = 50
    #: Random vehicle sizes per direction in the randomised suites (one seed each).
    random_vehicles: int = 100
    #: Tuning seeds per preset and direction of the η sweep.
    tuning_episodes: int = 20
    #: Seed of the random vehicle sizes.
    seed: int = 0
    sensor_noise: float = 0.0
    out_dir: str = "bench-results"
    plots: bool = True
    progress: bool = True
    extra: dict[str, str] = field(default_factory=dict)

    @classmethod
    def quick(cls, **kw: Any) -> BenchConfig:
        base = {"episodes": 6, "random_vehicles": 12, "tuning_episodes": 4}
        base.update(kw)
        return cls(**base)


# -- suites ---------------------------------------------------------------------------------


@functools.cache
def preset_lengths() -> dict[str, float]:
    """Body length (metres) of every preset, in the presets' order (read once)."""
    return {v["name"]: v["length_m"] for v in _adapark.vehicle_presets()}


def presets() -> list[str]:
    return list(preset_lengths())


def size_class(length_m: float) -> str:
    for lo, hi, label in SIZE_CLASSES:
        if lo <= length_m < hi:
            return label
    return SIZE_CLASSES[-1][2]


def random_sizes(n: int, ranges: tuple[tuple[float, float], ...], seed: int) -> list[tuple]:
    """``n`` (L, W) pairs drawn uniformly from ``ranges``, rounded to millimetres."""
    rng = np.random.default_rng(seed)
    (l_lo, l_hi), (w_lo, w_hi) = ranges
    return [
        (round(float(rng.uniform(l_lo, l_hi)), 3), round(float(rng.uniform(w_lo, w_hi)), 3))
        for _ in range(n)
    ]


def build_suites(config: BenchConfig) -> list[Group]:
    """The groups of episodes of ``config.suites``."""
    from adapark.train import TRAIN_GENERATOR

    names = presets()
    groups: list[Group] = []
    for suite in config.suites:
        if suite not in SUITES:
            raise InvalidConfigError(f"unknown suite {suite!r}; use {SUITES}")
        for reverse in (False, True):
            if suite == "paper":
                for scenario in _adapark.scenario_names():
                    groups.append(
                        Group(
                            suite,
                            scenario,
                            scenario,
                            reverse,
                            tuple(names),
                            tuple(names),
                            (0,) * len(names),
                        )
                    )
                continue
            generator, seed0, sizes, size_seed = (
                (TRAIN_GENERATOR, RANDOM_SEED0, RANDOM_SIZES, config.seed)
                if suite == "random"
                else (HELD_OUT_GENERATOR, HELD_OUT_SEED0, HELD_OUT_SIZES, config.seed + 1)
            )
            vehicles: list[Any] = []
            labels: list[str] = []
            seeds: list[int] = []
            if suite == "random":
                for v in names:
                    for s in range(config.episodes):
                        vehicles.append(v)
                        labels.append(v)
                        seeds.append(seed0 + s)
            for i, lw in enumerate(random_sizes(config.random_vehicles, sizes, size_seed)):
                vehicles.append(lw)
                labels.append(size_class(lw[0]))
                seeds.append(seed0 + 100_000 + i)
            groups.append(
                Group(
                    suite,
                    dict(generator),
                    "random" if suite == "random" else "held-out",
                    reverse,
                    tuple(vehicles),
                    tuple(labels),
                    tuple(seeds),
                )
            )
    return groups


# -- running ---------------------------------------------------------------------------------


def _batch(
    group: Group, planner: Planner, sensor_noise: float, trace: bool = False, eta: float = 0.0
) -> Any:
    scen = _config.resolve_scenario(group.scenario)
    cfg = _config.episode_config(
        planner=planner.variant if not planner.learned else "adaptive",
        reverse=group.reverse,
        sensor_noise=sensor_noise,
        record_trace=trace,
        config=None,
    )
    if not planner.learned:
        cfg["planner"]["eta"] = [eta] * 3
        mode, low, high, ticks = "planner", [], [], 1
    else:
        pol = planner.policy
        mode = pol.action_mode
        low, high = pol.action_low.tolist(), pol.action_high.tolist()
        ticks = int(pol.env_kwargs.get("ticks_per_step", 1)) if mode != "initial_k" else 1
    return _adapark.NativeBatch(
        len(group.seeds),
        scenario=scen.scenario,
        vehicle=group.vehicles[0],
        config_json=json.dumps(cfg),
        action_mode=mode,
        action_low=low,
        action_high=high,
        ticks_per_step=ticks,
        generator=scen.generator,
    )


def run_group(
    group: Group, planner: Planner, sensor_noise: float = 0.0, trace: bool = False
) -> tuple[list[str], list[dict[str, Any]], Any]:
    """Runs the group's episodes under ``planner``: outcomes, metrics per lane, the batch."""
    seeds, vehicles = list(group.seeds), list(group.vehicles)
    n = len(seeds)
    if not planner.learned:
        etas = [planner.eta_for(v) for v in vehicles]
        outcomes: list[str | None] = [None] * n
        metrics: list[dict[str, Any] | None] = [None] * n
        batch = None
        for eta in sorted(set(etas)):
            lanes = [i for i in range(n) if etas[i] == eta]
            batch = _batch(_subgroup(group, lanes), planner, sensor_noise, trace, eta)
            batch.reset([seeds[i] for i in lanes], vehicles=[vehicles[i] for i in lanes])
            batch.run_to_end()
            names = batch.outcomes()
            for j, i in enumerate(lanes):
                outcomes[i] = names[j]
                metrics[i] = batch.metrics(j)
        return [str(o) for o in outcomes], [m for m in metrics if m is not None], batch
    batch = _batch(group, planner, sensor_noise, trace)
    obs = batch.reset(seeds, vehicles=vehicles)
    policy = planner.policy
    if policy.action_mode == "initial_k":
        actions, _ = policy.predict(obs)
        batch.step(np.ascontiguousarray(actions, dtype=np.float32))
        return batch.outcomes(), [batch.metrics(i) for i in range(n)], batch
    outcomes = [None] * n
    metrics = [None] * n
    restart = np.zeros(n, dtype=bool)
    while any(o is None for o in outcomes):
        actions, _ = policy.predict(obs)
        lanes = np.flatnonzero(restart)
        obs, _, terminated, truncated = batch.step(
            np.ascontiguousarray(actions, dtype=np.float32),
            restart=restart if lanes.size else None,
            seeds=[seeds[i] for i in lanes] if lanes.size else None,
            vehicles=[vehicles[i] for i in lanes] if lanes.size else None,
        )
        ended = np.logical_or(terminated, truncated)
        names = batch.outcomes() if ended.any() else None
        for i in np.flatnonzero(ended):
            if outcomes[i] is None:
                outcomes[i] = names[i]
                metrics[i] = batch.metrics(int(i))
        # Lanes that ended restart (and are ignored) so that the batch can keep stepping.
        restart = ended
    return [str(o) for o in outcomes], [m for m in metrics if m is not None], batch


def _subgroup(group: Group, lanes: Sequence[int]) -> Group:
    return Group(
        group.suite,
        group.scenario,
        group.scenario_label,
        group.reverse,
        tuple(group.vehicles[i] for i in lanes),
        tuple(group.labels[i] for i in lanes),
        tuple(group.seeds[i] for i in lanes),
    )


def episode_rows(
    group: Group, planner: Planner, outcomes: Sequence[str], metrics: Sequence[dict[str, Any]]
) -> list[dict[str, Any]]:
    """One flat record per episode."""
    rows = []
    for i, (o, m) in enumerate(zip(outcomes, metrics, strict=True)):
        v = group.vehicles[i]
        spec = v if isinstance(v, tuple) else None
        row = {
            "suite": group.suite,
            "scenario": group.scenario_label,
            "direction": "reverse" if group.reverse else "forward",
            "planner": planner.name,
            "vehicle": group.labels[i],
            "vehicle_name": v if isinstance(v, str) else f"{v[0]:.3f}x{v[1]:.3f}",
            "length_m": spec[0] if spec else None,
            "seed": group.seeds[i],
            "outcome": o,
            "steps": int(m["steps"]),
        }
        for f in METRIC_FIELDS:
            row[f] = float(m[f])
        rows.append(row)
    return rows


# -- statistics ------------------------------------------------------------------------------


def wilson(k: int, n: int, z: float = 1.959964) -> tuple[float, float]:
    """95 % Wilson score interval of a proportion k/n."""
    if n == 0:
        return (0.0, 0.0)
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return (0.0 if k == 0 else max(0.0, c - h), 1.0 if k == n else min(1.0, c + h))


def aggregate(episodes: Iterable[dict[str, Any]], dt_s: float) -> list[dict[str, Any]]:
    """Rows per suite × planner × vehicle (and "all" per suite × planner)."""
    buckets: dict[tuple[str, str, str], list[dict[str, Any]]] = {}
    for e in episodes:
        for vehicle in (e["vehicle"], "all"):
            buckets.setdefault((e["suite"], e["planner"], vehicle), []).append(e)
    rows = []
    for (suite, planner, vehicle), eps in buckets.items():
        n = len(eps)
        row: dict[str, Any] = {"suite": suite, "planner": planner, "vehicle": vehicle, "n": n}
        for outcome in ("parked", "collision", "timeout"):
            k = sum(e["outcome"] == outcome for e in eps)
            lo, hi = wilson(k, n)
            row[outcome] = k / n
            row[f"{outcome}_ci95"] = [round(lo, 4), round(hi, 4)]
        parked = [e for e in eps if e["outcome"] == "parked"]
        row["time_to_park_s"] = (
            float(np.mean([e["steps"] for e in parked])) * dt_s if parked else None
        )
        for f in METRIC_FIELDS:
            pool = parked if f.startswith("final_") else eps
            row[f] = float(np.mean([e[f] for e in pool])) if pool else None
        rows.append(row)
    return rows


# -- the η sweep -------------------------------------------------------------------------------


def tune_eta(config: BenchConfig, tick: Callable[[], None] | None = None) -> dict[str, Any]:
    """Success rate of each η of :data:`ETA_SWEEP` on tuning seeds; the best η."""
    from adapark.train import TRAIN_GENERATOR

    names = presets()
    groups = [
        Group(
            "tuning",
            dict(TRAIN_GENERATOR),
            "random",
            rev,
            tuple(v for v in names for _ in range(config.tuning_episodes)),
            tuple(v for v in names for _ in range(config.tuning_episodes)),
            tuple(TUNING_SEED0 + s for _ in names for s in range(config.tuning_episodes)),
        )
        for rev in (False, True)
    ]
    per_eta: dict[float, dict[str, list[int]]] = {}
    for eta in ETA_SWEEP:
        counts = {v: [0, 0] for v in names}
        for g in groups:
            outcomes, _, _ = run_group(g, Planner("sweep", "adaptive", eta), config.sensor_noise)
            for v, o in zip(g.vehicles, outcomes, strict=True):
                counts[v][0] += o == "parked"
                counts[v][1] += 1
        per_eta[eta] = counts
        if tick:
            tick()

    def best(rate: Callable[[float], float]) -> float:
        # Ties go to the η nearest the paper's.
        return max(ETA_SWEEP, key=lambda e: (rate(e), -abs(e - DEFAULT_ETA)))

    def overall(e: float) -> float:
        return sum(c[0] for c in per_eta[e].values()) / sum(c[1] for c in per_eta[e].values())

    return {
        "eta_m2": best(overall),
        "eta_by_vehicle": {
            v: best(lambda e, v=v: per_eta[e][v][0] / per_eta[e][v][1]) for v in names
        },
        "success_by_eta": {str(e): overall(e) for e in ETA_SWEEP},
        "success_by_vehicle_and_eta": {
            v: {str(e): per_eta[e][v][0] / per_eta[e][v][1] for e in ETA_SWEEP} for v in names
        },
        "episodes": sum(len(g.seeds) for g in groups),
    }


# -- planners ----------------------------------------------------------------------------------


def resolve_planners(
    config: BenchConfig, tuning: dict[str, Any] | None
) -> tuple[list[Planner], list[str]]:
    """The planners to run and notes on those skipped (a shipped model that is missing)."""
    from adapark import policy as policy_mod

    planners, notes = [], []
    entries = [(p, None) for p in config.planners] + list(config.extra.items())
    for name, path in entries:
        if path is None and (name.endswith(".zip") or "/" in name):
            name, path = Path(name).stem, name
        if path is None and name in HEURISTICS:
            variant, eta = HEURISTICS[name]
            planners.append(Planner(name, variant, eta))
        elif path is None and name == "tuned-adaptive":
            if tuning is None:
                raise InvalidConfigError("tuned-adaptive needs the η sweep")
            planners.append(
                Planner(name, "adaptive", tuning["eta_m2"], eta_by_vehicle=tuning["eta_by_vehicle"])
            )
        else:
            if path is None:
                if name not in policy_mod.SHIPPED_MODELS:
                    raise InvalidConfigError(
                        f"unknown planner {name!r}: use {DEFAULT_PLANNERS}, a path to an SB3 "
                        "zip, or NAME=PATH.zip"
                    )
                shipped = policy_mod.shipped_model(name)
                if shipped is None:
                    notes.append(f"{name}: no model ships with this package; skipped")
                    continue
                path = str(shipped)
            try:
                pol = policy_mod.load_policy(path)
            except InvalidConfigError as e:
                if name in policy_mod.SHIPPED_MODELS and "stable-baselines3" in str(e):
                    notes.append(f"{name}: {e}; skipped")
                    continue
                raise
            planners.append(Planner(name, policy=pol, model_path=str(path)))
    return planners, notes


# -- the job -----------------------------------------------------------------------------------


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
        key=lambda r: (SUITES.index(r["suite"]), _vehicle_order(r["vehicle"]), order[r["planner"]])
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


def _vehicle_order(label: str) -> tuple[int, int]:
    names = presets()
    if label in names:
        return (0, names.index(label))
    classes = [c[2] for c in SIZE_CLASSES]
    if label in classes:
        return (1, classes.index(label))
    return (2, 0)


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


# -- outputs -----------------------------------------------------------------------------------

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
    suites = [s for s in SUITES if any(r["suite"] == s for r in rows)]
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
        lines.append(f"| {p} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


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
    for o in ("parked", "collision", "timeout"):
        fields += [o, f"{o}_ci95_lo", f"{o}_ci95_hi"]
    fields += ["time_to_park_s", *METRIC_FIELDS]
    with (out / "bench.csv").open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in rows:
            flat = {k: r.get(k) for k in fields if k in r}
            for o in ("parked", "collision", "timeout"):
                flat[f"{o}_ci95_lo"], flat[f"{o}_ci95_hi"] = r[f"{o}_ci95"]
            w.writerow(flat)
    (out / "bench.md").write_text(markdown_report(report))


def markdown_report(report: dict[str, Any]) -> str:
    """The report as Markdown: summary, η sweep, one table per suite, the plots."""
    parts = ["# adapark bench", ""]
    parts += [f"{report['episodes']} episodes in {report['wall_time_s']} s.", ""]
    for note in report["skipped"]:
        parts.append(f"- {note}")
    parts += ["## Success rate (%, 95% Wilson interval)", "", summary_table(report["rows"]), ""]
    if report["tuning"]:
        t = report["tuning"]
        sweep = ", ".join(f"{float(e):g}: {100 * r:.1f} %" for e, r in t["success_by_eta"].items())
        per = ", ".join(f"{v} {e:g}" for v, e in t["eta_by_vehicle"].items())
        parts += [
            f"tuned-adaptive: the best η per preset of a sweep on {t['episodes']} tuning "
            f"episodes (m²: {per}; sizes between presets take the η of the nearest length). "
            f"Success over all presets by η: {sweep}.",
            "",
        ]
    for suite in SUITES:
        if any(r["suite"] == suite for r in report["rows"]):
            parts += [f"## Suite `{suite}`", "", markdown_table(report["rows"], suite), ""]
    for name in report.get("plots", []):
        parts += [f"![{name}]({name})", ""]
    return "\n".join(parts)


def terminal_table(report: dict[str, Any]) -> str:
    """What ``adapark bench`` prints: the summary and where the files went."""
    lines = [summary_table(report["rows"]), ""]
    if report["tuning"]:
        per = ", ".join(f"{v} {e:g}" for v, e in report["tuning"]["eta_by_vehicle"].items())
        lines.append(f"tuned-adaptive η per preset (m²): {per}")
    for note in report["skipped"]:
        lines.append(note)
    lines.append(
        f"{report['episodes']} episodes in {report['wall_time_s']} s; "
        f"tables in {report['config']['out_dir']}/bench.md, .csv, .json"
    )
    return "\n".join(lines)


# -- plots -------------------------------------------------------------------------------------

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
    rows = report["rows"]
    for suite in ("random", "held-out"):
        if any(r["suite"] == suite for r in rows):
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


# -- command line ------------------------------------------------------------------------------


def add_arguments(p: Any) -> None:
    """The options of ``adapark bench``."""
    p.add_argument(
        "--planners",
        default=",".join(DEFAULT_PLANNERS),
        help="comma-separated planners: names, paths to SB3 zips, NAME=PATH.zip "
        f"(default {','.join(DEFAULT_PLANNERS)})",
    )
    p.add_argument("--suites", default=",".join(SUITES), help=f"comma-separated of {SUITES}")
    p.add_argument("--episodes", type=int, help="seeds per preset and direction (default 50)")
    p.add_argument(
        "--random-vehicles",
        type=int,
        dest="random_vehicles",
        help="random sizes per direction (default 100)",
    )
    p.add_argument("--seed", type=int, default=0, help="seed of the random vehicle sizes")
    p.add_argument("--sensor-noise", type=float, default=0.0, dest="sensor_noise")
    p.add_argument("--quick", action="store_true", help="a small version (under a minute)")
    p.add_argument("--out", default="bench-results", help="output directory")
    p.add_argument("--no-plots", action="store_true")
    p.add_argument("--no-progress", action="store_true")
    p.add_argument("--json", action="store_true", help="print the report as JSON")


def config_from_args(args: Any) -> BenchConfig:
    planners: list[str] = []
    extra: dict[str, str] = {}
    for entry in (e.strip() for e in args.planners.split(",")):
        if not entry:
            continue
        if "=" in entry:
            name, path = entry.split("=", 1)
            extra[name] = path
        else:
            planners.append(entry)
    if not planners and not extra:
        raise InvalidConfigError("--planners names no planner")
    kw: dict[str, Any] = {
        "planners": tuple(planners),
        "suites": tuple(s.strip() for s in args.suites.split(",") if s.strip()),
        "seed": args.seed,
        "sensor_noise": args.sensor_noise,
        "out_dir": args.out,
        "plots": not args.no_plots,
        "progress": not args.no_progress,
        "extra": extra,
    }
    for k in ("episodes", "random_vehicles"):
        v = getattr(args, k)
        if v is not None:
            if v < 1:
                raise InvalidConfigError(f"--{k.replace('_', '-')} must be >= 1, got {v}")
            kw[k] = v
    if not (math.isfinite(args.sensor_noise) and 0.0 <= args.sensor_noise < 1.0):
        raise InvalidConfigError(f"--sensor-noise must be in [0, 1) m, got {args.sensor_noise}")
    return BenchConfig.quick(**kw) if args.quick else BenchConfig(**kw)


def run_cli(args: Any) -> int:
    config = config_from_args(args)

    def log(msg: str) -> None:
        print(msg, file=sys.stderr)

    report = run(config, log)
    if args.json:
        print(json.dumps(report))
    else:
        print(terminal_table(report))
    return 0
