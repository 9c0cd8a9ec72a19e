"""``adapark speed``: env-steps per second on this machine, single and vectorised.

The workload is ``adapark/Parking-v0`` in ``paper-static`` with ``action_mode="eta"`` and one
control tick per step, under random actions of the action space sampled once before the clock
starts. Each configuration runs for ``seconds`` of wall time after a warm-up; episodes reset as
they end (inside the timing, as they would in training). When highway-env is importable its
``parking-v0`` single env (default configuration) is measured in the same run for comparison.

The ``engine`` rows are the ceiling the environments stand under: whole episodes of the same
scenario and car run to their end inside one native call by the planner (``run_to_end``), with
no Python between ticks, on the calling thread (1 lane) and on rayon's pool (1,024 lanes).
Their rate is ticks per second; an env-step of the workload is one tick, so no vector env can
step faster than the 1,024-lane row on this machine.
"""

from __future__ import annotations

import os
import platform
import statistics
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field, replace
from typing import Any

import gymnasium as gym
import numpy as np

ENV_ID = "adapark/Parking-v0"
WORKLOAD: dict[str, Any] = {
    "env_id": ENV_ID,
    "scenario": "paper-static",
    "action_mode": "eta",
    "ticks_per_step": 1,
}
#: Action batches sampled up front and cycled through.
ACTION_POOL = 64
#: Lane counts of the engine's ceiling: the calling thread alone, and every core.
ENGINE_LANES = (1, 1024)


#: The ratios of a report: name -> (kind, lanes) of the numerator and of the denominator.
RATIOS: dict[str, tuple[tuple[str, int], tuple[str, int]]] = {
    "native_256_vs_sync_256": (("native", 256), ("sync", 256)),
    "single_vs_highway_env": (("single", 1), ("highway", 1)),
    "engine_1024_vs_sync_256": (("engine", 1024), ("sync", 256)),
    "native_1024_vs_engine_1024": (("native", 1024), ("engine", 1024)),
}


@dataclass
class Measurement:
    """One configuration's throughput (over several rounds: the median round's)."""

    name: str
    kind: str
    num_envs: int
    env_steps_per_s: float
    calls: int
    elapsed_s: float
    #: The rate of each round, in the order measured.
    per_round: list[float] = field(default_factory=list)


def machine() -> dict[str, Any]:
    """CPU model, cores, platform and versions."""
    model = platform.processor() or "unknown"
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    try:
        usable = len(os.sched_getaffinity(0))
    except AttributeError:
        usable = os.cpu_count() or 1
    import adapark

    return {
        "cpu": model,
        "logical_cores": os.cpu_count(),
        "usable_cores": usable,
        "rayon_threads": os.environ.get("RAYON_NUM_THREADS", "default (one per core)"),
        "platform": platform.platform(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "gymnasium": gym.__version__,
        "adapark": adapark.__version__,
    }


def _timed(step: Callable[[int], None], seconds: float, warmup: int) -> tuple[int, float]:
    """Calls ``step(i)`` for ``seconds`` after ``warmup`` calls; returns calls and time."""
    for i in range(warmup):
        step(i)
    calls = 0
    start = time.perf_counter()
    deadline = start + seconds
    while True:
        step(calls)
        calls += 1
        if time.perf_counter() >= deadline:
            break
    return calls, time.perf_counter() - start


def _pool(space: gym.spaces.Box, shape: tuple[int, ...], seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    low = np.broadcast_to(space.low, shape)
    high = np.broadcast_to(space.high, shape)
    return rng.uniform(low, high, size=(ACTION_POOL, *shape)).astype(space.dtype)


def single_env(env: gym.Env, name: str, kind: str, seconds: float) -> Measurement:
    """A single Gymnasium env, reset when its episode ends."""
    actions = _pool(env.action_space, env.action_space.shape)
    env.reset(seed=0)

    def step(i: int) -> None:
        _, _, terminated, truncated, _ = env.step(actions[i % ACTION_POOL])
        if terminated or truncated:
            env.reset()

    calls, elapsed = _timed(step, seconds, warmup=5)
    env.close()
    return Measurement(name, kind, 1, calls / elapsed, calls, elapsed)


def vector_env(env: Any, name: str, kind: str, seconds: float) -> Measurement:
    """A Gymnasium vector env (it resets ended lanes itself)."""
    n = env.num_envs
    actions = _pool(env.single_action_space, (n, *env.single_action_space.shape))
    env.reset(seed=0)

    def step(i: int) -> None:
        env.step(actions[i % ACTION_POOL])

    calls, elapsed = _timed(step, seconds, warmup=3)
    env.close()
    return Measurement(name, kind, n, calls * n / elapsed, calls, elapsed)


def sb3_env(env: Any, name: str, seconds: float) -> Measurement:
    """A stable-baselines3 VecEnv."""
    n = env.num_envs
    actions = _pool(env.action_space, (n, *env.action_space.shape))
    env.seed(0)
    env.reset()

    def step(i: int) -> None:
        env.step(actions[i % ACTION_POOL])

    calls, elapsed = _timed(step, seconds, warmup=3)
    env.close()
    return Measurement(name, "sb3", n, calls * n / elapsed, calls, elapsed)


def engine(num_lanes: int, seconds: float) -> Measurement:
    """The engine's ceiling: ``num_lanes`` episodes run to their end in Rust, ticks per second.

    Rounds of one ``reset`` and one ``run_to_end`` of every lane (``action_mode="planner"``,
    the workload's scenario and the envs' default car and planner) repeat until ``seconds`` of
    ``run_to_end`` time have passed; only that call is timed. ``calls`` counts the rounds.
    """
    from adapark.envs._base import native_spec

    none = np.zeros(0, dtype=np.float32)
    batch = native_spec(
        action_mode="planner", action_low=none, action_high=none, scenario=WORKLOAD["scenario"]
    ).batch(num_lanes)
    ticks, calls, elapsed = 0, 0, 0.0
    while calls == 0 or elapsed < seconds:
        batch.reset(list(range(calls * num_lanes, (calls + 1) * num_lanes)))
        start = time.perf_counter()
        batch.run_to_end()
        elapsed += time.perf_counter() - start
        ticks += sum(int(batch.lane_info(i)["ticks"]) for i in range(num_lanes))
        calls += 1
    batch.close()
    return Measurement(
        "engine: episodes run to the end in Rust",
        "engine",
        num_lanes,
        ticks / elapsed,
        calls,
        elapsed,
    )


def run(
    seconds: float = 2.0, progress: Callable[[str], None] | None = None, rounds: int = 1
) -> dict[str, Any]:
    """Measures every configuration; returns the report (see ``adapark speed --json``).

    With ``rounds`` > 1 the whole sequence is measured that many times, each configuration for
    ``seconds`` a round; a row's rate is the median of its rounds and a ratio the median of the
    rounds' ratios, each taken within one round. A load that comes and goes on a shared
    machine then moves one round of a ratio, not the report.
    """
    import adapark  # noqa: F401  (registers the envs)
    from adapark._adapark import InvalidConfigError

    if isinstance(rounds, bool) or not isinstance(rounds, int) or rounds < 1:
        raise InvalidConfigError(f"rounds must be an int >= 1, got {rounds!r}")

    kwargs = {k: v for k, v in WORKLOAD.items() if k != "env_id"}
    plans: list[tuple[str, Callable[[], Measurement]]] = [
        (
            "single",
            lambda: single_env(gym.make(ENV_ID, **kwargs), "gymnasium.make", "single", seconds),
        ),
    ]
    for n in (16, 256):
        plans.append(
            (
                f"sync-{n}",
                lambda n=n: vector_env(
                    gym.make_vec(ENV_ID, num_envs=n, vectorization_mode="sync", **kwargs),
                    "SyncVectorEnv",
                    "sync",
                    seconds,
                ),
            )
        )
    for n in (1, 16, 256, 1024):
        plans.append(
            (
                f"native-{n}",
                lambda n=n: vector_env(
                    gym.make_vec(ENV_ID, num_envs=n, **kwargs), "native make_vec", "native", seconds
                ),
            )
        )
    try:
        from adapark.sb3 import ParkingVecEnv
    except ImportError:
        ParkingVecEnv = None
    if ParkingVecEnv is not None:
        plans.append(
            ("sb3-256", lambda: sb3_env(ParkingVecEnv(256, **kwargs), "adapark.sb3", seconds))
        )
    for n in ENGINE_LANES:
        plans.append((f"engine-{n}", lambda n=n: engine(n, seconds)))
    highway = _highway_env()
    if highway is not None:
        plans.append(
            (
                "highway",
                lambda: single_env(
                    gym.make("parking-v0"), "highway-env parking-v0", "highway", seconds
                ),
            )
        )
    measured: list[list[Measurement]] = []
    for r in range(rounds):
        done: list[Measurement] = []
        for label, plan in plans:
            if progress is not None:
                progress(label if rounds == 1 else f"{label} (round {r + 1} of {rounds})")
            done.append(plan())
        measured.append(done)
    results = [_merged([done[k] for done in measured]) for k in range(len(plans))]
    ratios = {name: _median([_ratios(done)[name] for done in measured]) for name in RATIOS}
    return {
        "machine": machine(),
        "workload": {**WORKLOAD, "actions": "uniform in the action space, sampled up front"},
        "seconds": seconds,
        "rounds": rounds,
        "highway_env": highway,
        "results": [asdict(m) for m in results],
        "ratios": ratios,
    }


def _merged(rounds: list[Measurement]) -> Measurement:
    """One configuration's rounds as one row: the median rate, calls and time summed."""
    rates = [m.env_steps_per_s for m in rounds]
    return replace(
        rounds[0],
        env_steps_per_s=statistics.median(rates),
        calls=sum(m.calls for m in rounds),
        elapsed_s=sum(m.elapsed_s for m in rounds),
        per_round=rates,
    )


def _ratios(done: list[Measurement]) -> dict[str, float | None]:
    """The ratios of one round."""
    by = {(m.kind, m.num_envs): m.env_steps_per_s for m in done}
    return {name: _ratio(by.get(a), by.get(b)) for name, (a, b) in RATIOS.items()}


def _median(values: list[float | None]) -> float | None:
    """The median, or None when a round had no value (highway-env not installed)."""
    if any(v is None for v in values):
        return None
    return statistics.median(v for v in values if v is not None)


def _ratio(a: float | None, b: float | None) -> float | None:
    return None if a is None or b is None or b == 0 else a / b


def _highway_env() -> str | None:
    """highway-env's version when it is importable (it registers ``parking-v0``)."""
    try:
        import highway_env
    except ImportError:
        return None
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("highway-env")
    except PackageNotFoundError:
        return str(getattr(highway_env, "__version__", "unknown"))


def table(report: dict[str, Any]) -> str:
    """The report as a Markdown table with the machine and the ratios."""
    m = report["machine"]
    rounds = int(report.get("rounds", 1))
    lines = [
        f"Machine: {m['cpu']}, {m['usable_cores']} usable cores ({m['logical_cores']} logical), "
        f"{m['platform']}, Python {m['python']}",
        f"Workload: {ENV_ID}, scenario paper-static, action_mode eta, 1 tick per step, "
        f"{report['seconds']:g} s per configuration"
        + (f" and round, median of {rounds} rounds" if rounds > 1 else ""),
        "",
        "| environment | lanes | env-steps/s | calls/s |"
        + (" rounds (min-max) |" if rounds > 1 else ""),
        "|---|---:|---:|---:|" + ("---:|" if rounds > 1 else ""),
    ]
    for r in report["results"]:
        line = (
            f"| {r['name']} | {r['num_envs']} | {r['env_steps_per_s']:,.0f} | "
            f"{r['calls'] / r['elapsed_s']:,.0f} |"
        )
        if rounds > 1:
            per = r.get("per_round") or [r["env_steps_per_s"]]
            line += f" {min(per):,.0f}-{max(per):,.0f} |"
        lines.append(line)
    ratios = report["ratios"]
    lines.append("")
    lines.append(
        "engine rows: ticks/s of whole episodes run in Rust (one tick = one env-step here), "
        "the ceiling of every row above"
    )
    lines.append(f"native N=256 / SyncVectorEnv N=256: {_fmt(ratios['native_256_vs_sync_256'])}")
    lines.append(
        "engine N=1024 / SyncVectorEnv N=256 (the most a vector env could reach here): "
        f"{_fmt(ratios.get('engine_1024_vs_sync_256'))}"
    )
    share = ratios.get("native_1024_vs_engine_1024")
    lines.append(
        "native N=1024 / engine N=1024: " + ("n/a" if share is None else f"{100 * share:.0f} %")
    )
    if report["highway_env"] is None:
        lines.append("single / highway-env parking-v0: highway-env not installed")
    else:
        lines.append(
            f"single / highway-env {report['highway_env']} parking-v0: "
            f"{_fmt(ratios['single_vs_highway_env'])}"
        )
    return "\n".join(lines)


def _fmt(x: float | None) -> str:
    return "n/a" if x is None else f"{x:,.1f}×"
