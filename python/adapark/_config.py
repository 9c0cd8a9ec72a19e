"""Turns the environments' keywords into the native batch's arguments."""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from adapark import _adapark
from adapark._adapark import InvalidConfigError, InvalidScenarioError, InvalidVehicleError

#: Planner variants of the paper's experiments, as the ``planner`` keyword spells them.
PLANNER_VARIANTS = ("adaptive", "dimension-aware", "static")

#: Scenario generator of the training suite (and of ``adapark bench``'s "random" suite):
#: the core's GeneratorConfig defaults (solvable by construction: a 3 m corridor past every
#: obstacle, the start and the slot's approach clear). Here, not in ``adapark.train``, so that
#: the bench reads it without importing stable-baselines3 and torch.
TRAIN_GENERATOR: dict[str, Any] = {}

#: Shared with the native module (one definition, in the Rust core): the largest η of the
#: ``"eta"`` action space by default, the bound of each ΔKi of ``"delta_k"``, the range of the
#: initial Ki of ``InitialK-v0``, the K and speed observation bounds.
DEFAULT_ETA_MAX = _adapark.DEFAULT_ETA_MAX
DELTA_K_MAX = _adapark.DELTA_K_MAX
INITIAL_K_RANGE = _adapark.INITIAL_K_RANGE
K_OBS_MAX = _adapark.K_OBS_MAX
SPEED_OBS_MAX = _adapark.SPEED_OBS_MAX

#: The reward presets by name (weights of ``adapark.REWARD_TERM_NAMES``), from the core:
#: ``"shaped"`` (progress 1 per metre, clearance 0.1, time 0.01 per tick, success 10,
#: collision 10) and ``"success"`` (+1 when parked, nothing else).
REWARD_PRESETS: dict[str, dict[str, float]] = {
    name: dict(weights) for name, weights in _adapark.REWARD_PRESETS.items()
}


def default_reward(action_mode: str) -> str:
    """The reward preset an env uses when ``reward`` is not given: ``"success"`` for
    ``InitialK-v0`` (``action_mode="initial_k"``, a bandit whose return is then the parked
    indicator), ``"shaped"`` for ``Parking-v0`` (dense credit over up to 2400 ticks)."""
    return "success" if action_mode == "initial_k" else "shaped"


def reward_weights(reward: Any, what: str = "reward") -> dict[str, float]:
    """The weights of a ``reward`` keyword: a preset name (``REWARD_PRESETS``) or a dict of
    weights by term name (terms left out weigh 0). Raises ``InvalidConfigError`` naming
    ``what`` and the weight."""
    if isinstance(reward, str):
        if reward not in REWARD_PRESETS:
            raise InvalidConfigError(
                f"{what} must be one of {sorted(REWARD_PRESETS)} or a dict of weights, "
                f"got {reward!r}"
            )
        return dict(REWARD_PRESETS[reward])
    if not isinstance(reward, Mapping):
        raise InvalidConfigError(
            f"{what} must be one of {sorted(REWARD_PRESETS)} or a dict of weights, "
            f"got {type(reward).__name__}"
        )
    names = tuple(_adapark.REWARD_TERM_NAMES)
    unknown = sorted(str(k) for k in reward if k not in names)
    if unknown:
        raise InvalidConfigError(f"{what}: unknown weights {unknown}; known: {list(names)}")
    weights = dict.fromkeys(names, 0.0)
    for name, value in reward.items():
        if not _is_number(value) or not math.isfinite(value) or value < 0:
            raise InvalidConfigError(f"{what}.{name} must be a finite number >= 0, got {value!r}")
        weights[name] = float(value)
    return weights


@dataclass(frozen=True)
class ScenarioArg:
    """A resolved ``scenario`` keyword: what the native batch takes."""

    scenario: str
    generator: str | None
    world_size_m: tuple[float, float]
    label: str


def resolve_scenario(scenario: Any) -> ScenarioArg:
    """An embedded name, a path to a JSON file, a scenario dict, a generator dict or "random"."""
    if isinstance(scenario, os.PathLike):
        scenario = os.fspath(scenario)
    if isinstance(scenario, str):
        if scenario == "random":
            return _generated({})
        text = _adapark.scenario_json(scenario)
        world = json.loads(text)["world"]
        return ScenarioArg(scenario, None, (world["width_m"], world["height_m"]), scenario)
    if isinstance(scenario, Mapping):
        if "version" in scenario:
            text = _adapark.validate_scenario(json.dumps(dict(scenario)), "scenario dict")
            parsed = json.loads(text)
            world = parsed["world"]
            return ScenarioArg(
                text, None, (world["width_m"], world["height_m"]), parsed.get("name", "dict")
            )
        return _generated(dict(scenario))
    raise InvalidScenarioError(
        "scenario must be an embedded name, a path to a JSON file, a scenario dict, "
        f'a generator dict or "random", got {type(scenario).__name__}'
    )


def _generated(config: dict[str, Any]) -> ScenarioArg:
    text = json.dumps(config)
    # The largest world of any seed and car: a bounded slot lengthens the road.
    world = _adapark.generator_world_size(text)
    return ScenarioArg("empty", text, world, "random")


@dataclass(frozen=True)
class VehicleArg:
    """A resolved ``vehicle`` keyword: a fixed vehicle or a set sampled at each reset."""

    choices: tuple[str | tuple[float, float], ...]
    random: bool
    max_aspect: float

    @property
    def first(self) -> str | tuple[float, float]:
        return self.choices[0]

    def sample(self, rng: np.random.Generator) -> str | tuple[float, float]:
        if not self.random:
            return self.choices[0]
        return self.choices[int(rng.integers(len(self.choices)))]


def resolve_vehicle(vehicle: Any) -> VehicleArg:
    """A preset name, ``(L, W)`` in metres, a mapping of vehicle fields (or its JSON text),
    ``"random"`` or a sequence of those.

    A mapping gives some of the fields ``name``, ``length_m``, ``width_m``, ``wheelbase_m``,
    ``rear_overhang_m``, ``front_overhang_m``, ``max_steer_rad``, ``max_steer_rate_rad_s``,
    ``cruise_speed_m_s`` (``width_m`` and the length, as ``length_m`` or as the wheelbase and
    both overhangs, required), the others taken from the nearest preset as for ``(L, W)``; it
    becomes its JSON text (keys sorted), which every vehicle argument takes.
    """
    if isinstance(vehicle, str) and vehicle == "random":
        names = tuple(v["name"] for v in _adapark.vehicle_presets())
        return _vehicles(names, random=True)
    if isinstance(vehicle, str):
        return _vehicles((vehicle,), random=False)
    if isinstance(vehicle, Mapping):
        return _vehicles((_adapark.vehicle_fields_json(vehicle),), random=False)
    if isinstance(vehicle, Sequence) and len(vehicle) == 2 and all(_is_number(v) for v in vehicle):
        return _vehicles(((float(vehicle[0]), float(vehicle[1])),), random=False)
    if isinstance(vehicle, Sequence) and len(vehicle) > 0:
        choices = tuple(_choice(v) for v in vehicle if _is_choice(v))
        if len(choices) == len(vehicle):
            return _vehicles(choices, random=True)
    raise InvalidVehicleError(
        'vehicle must be a preset name, (length_m, width_m), a dict of vehicle fields, "random" '
        f"or a list of those, got {vehicle!r}"
    )


def _is_choice(v: Any) -> bool:
    return isinstance(v, str | Mapping) or (isinstance(v, Sequence) and len(v) == 2)


def _choice(v: Any) -> str | tuple[float, float]:
    """One entry of a list of vehicles as the native batch takes it."""
    if isinstance(v, str):
        return v
    if isinstance(v, Mapping):
        return _adapark.vehicle_fields_json(v)
    try:
        return (float(v[0]), float(v[1]))
    except (TypeError, ValueError):
        raise InvalidVehicleError(
            f"vehicle (length_m, width_m) must be two numbers, got {v!r}"
        ) from None


def vehicle_label(vehicle: str | tuple[float, float]) -> str:
    """A short name of a resolved vehicle choice for tables: the preset, ``"LxW m"`` or the
    name of a vehicle given by its fields (``"custom-LxW"`` unless it has one)."""
    if isinstance(vehicle, tuple):
        return f"{vehicle[0]:g}x{vehicle[1]:g} m"
    if not vehicle.lstrip().startswith("{"):
        return vehicle
    spec = _adapark.vehicle_spec(vehicle)
    return str(spec["name"]) or f"custom-{spec['length_m']:g}x{spec['width_m']:g}"


def _is_number(v: Any) -> bool:
    return isinstance(v, int | float | np.integer | np.floating) and not isinstance(v, bool)


def _vehicles(choices: tuple[str | tuple[float, float], ...], random: bool) -> VehicleArg:
    aspect = 0.0
    for c in choices:
        spec = _adapark.vehicle_spec(c)
        aspect = max(aspect, spec["length_m"] / spec["width_m"])
    return VehicleArg(choices, random, aspect)


def episode_config(
    *,
    planner: str,
    reverse: bool,
    sensor_noise: float,
    record_trace: bool,
    config: Mapping[str, Any] | None,
    reward: Any = None,
    default: str = "shaped",
) -> dict[str, Any]:
    """The episode configuration: defaults, then ``config`` overrides, then the keywords.

    The reward: ``reward`` (a preset or weights); without it ``config["reward"]`` overrides the
    core's default weights (the shaped ones) as before; without either, the preset ``default``.
    """
    if planner not in PLANNER_VARIANTS:
        raise InvalidConfigError(f"planner must be one of {PLANNER_VARIANTS}, got {planner!r}")
    if not (isinstance(sensor_noise, int | float) and math.isfinite(sensor_noise)):
        raise InvalidConfigError(f"sensor_noise must be a finite number, got {sensor_noise!r}")
    merged: dict[str, Any] = json.loads(_adapark.default_config_json())
    for key, value in (config or {}).items():
        if isinstance(value, Mapping) and isinstance(merged.get(key), dict):
            merged[key] = {**merged[key], **value}
        else:
            merged[key] = value
    if reward is not None:
        if config is not None and "reward" in config:
            raise InvalidConfigError(
                "reward and config['reward'] both set the reward weights; give one of them"
            )
        merged["reward"] = reward_weights(reward)
    elif config is None or "reward" not in config:
        merged["reward"] = reward_weights(default)
    merged["reverse"] = bool(reverse)
    merged["record_trace"] = bool(record_trace) or bool(merged.get("record_trace", False))
    merged["planner"]["variant"] = planner
    merged["sensors"]["noise_std_m"] = float(sensor_noise)
    return merged


def observation_bounds(
    config: Mapping[str, Any], world_size_m: tuple[float, float], max_aspect: float
) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper bounds of the 26 observations (see ``OBS_NAMES``)."""
    max_range = config["sensors"]["max_range_m"]
    if isinstance(max_range, bool) or not isinstance(max_range, int | float):
        raise InvalidConfigError(
            f"episode configuration: sensors.max_range_m must be a number, got {max_range!r}"
        )
    low, high = _adapark.observation_bounds(float(max_range), world_size_m, max_aspect)
    return np.asarray(low, dtype=np.float32), np.asarray(high, dtype=np.float32)


def seed_from(rng: np.random.Generator) -> int:
    """A 63-bit episode seed drawn from the env's generator."""
    return int(rng.integers(0, 2**63 - 1))
