"""Running a group of episodes under a planner, and one flat record per episode.

Heuristic planners run every episode to its end in Rust (``run_to_end``); learned ones step
the native batch from Python with the policy's ``predict``. Every episode has a fixed seed.
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from typing import Any

import numpy as np

from adapark import _adapark, _config
from adapark.bench.planners import Planner
from adapark.bench.suites import Group

METRIC_FIELDS = (
    "min_clearance_m",
    "path_length_m",
    "final_position_error_m",
    "final_heading_error_rad",
    "steering_effort_rad",
)


def _batch(
    group: Group,
    planner: Planner,
    sensor_noise: float,
    trace: bool = False,
    setting: tuple[float, ...] = (1.0, 1.0, 1.0, 0.0, 0.0, 0.0),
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
        # A heuristic's initial K and η go in the episode config, so it runs to its end in Rust.
        cfg["planner"]["initial_k"] = list(setting[:3])
        cfg["planner"]["eta"] = list(setting[3:])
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


#: Rows of one forward pass of a learned policy. A batched forward pass is not, in floating
#: point, the same for every batch size (torch picks its kernels by the batch's shape), so a
#: learned planner's batch is always predicted in blocks of this many rows from its first lane:
#: a lane's actions then depend only on its block, and a group split into jobs at multiples of
#: this size (``adapark.bench.jobs``) acts exactly as the whole group.
PREDICT_BLOCK = 128


def predict_blocks(
    policy: Any, obs: np.ndarray, state: Any = None, episode_start: Any = None
) -> tuple[np.ndarray, Any]:
    """``policy.predict``'s actions and state for ``obs``, computed in blocks of
    :data:`PREDICT_BLOCK` rows. A state is per lane (a frame-stacked policy's last
    observations) and passed back only when the policy returned one: a policy whose state is
    None is called as ``predict(obs)``."""
    b = PREDICT_BLOCK
    if len(obs) <= b:
        actions, state = _predict(policy, obs, state, episode_start)
        return np.asarray(actions), state
    out = [
        _predict(
            policy,
            obs[i : i + b],
            None if state is None else state[i : i + b],
            None if episode_start is None else episode_start[i : i + b],
        )
        for i in range(0, len(obs), b)
    ]
    states = [s for _, s in out]
    actions = np.concatenate([np.asarray(a) for a, _ in out])
    return actions, (None if states[0] is None else np.concatenate(states))


def _predict(policy: Any, obs: np.ndarray, state: Any, episode_start: Any) -> tuple[Any, Any]:
    if state is None:
        return policy.predict(obs)
    return policy.predict(obs, state=state, episode_start=episode_start)


def run_group(
    group: Group,
    planner: Planner,
    sensor_noise: float = 0.0,
    trace: bool = False,
) -> tuple[list[str], list[dict[str, Any]], Any]:
    """Runs the group's episodes under ``planner``: outcomes, metrics per lane, the batch."""
    seeds, vehicles = list(group.seeds), list(group.vehicles)
    n = len(seeds)
    if not planner.learned:
        settings = [planner.setting_for(v) for v in vehicles]
        outcomes: list[str | None] = [None] * n
        metrics: list[dict[str, Any] | None] = [None] * n
        batch = None
        for setting in sorted(set(settings)):
            lanes = [i for i in range(n) if settings[i] == setting]
            batch = _batch(_subgroup(group, lanes), planner, sensor_noise, trace, setting)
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
        actions, _ = predict_blocks(policy, obs)
        batch.step(np.ascontiguousarray(actions, dtype=np.float32))
        return batch.outcomes(), [batch.metrics(i) for i in range(n)], batch
    outcomes = [None] * n
    metrics = [None] * n
    restart = np.zeros(n, dtype=bool)
    # The policy's state (a frame-stacked model's last observations; None for the others):
    # None starts every lane at the reset. Lanes that ended are restarted below and are
    # marked as starting then (their new episodes are ignored).
    state = None
    while any(o is None for o in outcomes):
        actions, state = predict_blocks(policy, obs, state, restart)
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
            "vehicle_name": _config.vehicle_label(v)
            if isinstance(v, str)
            else f"{v[0]:.3f}x{v[1]:.3f}",
            "length_m": spec[0] if spec else None,
            "seed": group.seeds[i],
            "outcome": o,
            "steps": int(m["steps"]),
        }
        for f in METRIC_FIELDS:
            row[f] = float(m[f])
        rows.append(row)
    return rows
