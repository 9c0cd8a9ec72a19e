"""adapark: Gymnasium environments over a Rust simulation of the vehicle-size-adaptive fuzzy
parking planner of Nakrani & Joshi (2021).

``import adapark`` registers ``adapark/Parking-v0`` and ``adapark/InitialK-v0``::

    import gymnasium as gym
    import adapark

    env = gym.make("adapark/Parking-v0", action_mode="eta", vehicle="range-rover")
    obs, info = env.reset(seed=0)

    envs = gym.make_vec("adapark/Parking-v0", num_envs=256)  # native: one Rust call per step
    obs, infos = envs.reset(seed=0)  # lane i runs the episodes of a single env seeded i
"""

from __future__ import annotations

import json
from typing import Any

from gymnasium.envs.registration import register, registry

from adapark._adapark import (
    DEFAULT_ETA,
    OBS_NAMES,
    OBS_SIZE,
    OUTCOME_NAMES,
    REWARD_PRESETS,
    REWARD_TERM_NAMES,
    AdaparkError,
    CallOrderError,
    InvalidActionError,
    InvalidConfigError,
    InvalidScenarioError,
    InvalidVehicleError,
    NativeBatch,
    __version__,
    default_config_json,
    scenario_json,
    scenario_names,
    simulate,
)
from adapark._adapark import vehicle_presets as _vehicle_presets
from adapark.envs import InitialKEnv, InitialKVectorEnv, ParkingEnv, ParkingVectorEnv

__all__ = [
    "DEFAULT_ETA",
    "OBS_NAMES",
    "OBS_SIZE",
    "OUTCOME_NAMES",
    "REWARD_PRESETS",
    "REWARD_TERM_NAMES",
    "AdaparkError",
    "CallOrderError",
    "InitialKEnv",
    "InitialKVectorEnv",
    "InvalidActionError",
    "InvalidConfigError",
    "InvalidScenarioError",
    "InvalidVehicleError",
    "NativeBatch",
    "ParkingEnv",
    "ParkingVectorEnv",
    "__version__",
    "scenario_json",
    "scenario_names",
    "simulate",
    "vehicle_presets",
]


def vehicle_presets() -> list[dict[str, Any]]:
    """The vehicle presets, smallest first: name, dimensions (m), limits and source."""
    return _vehicle_presets()


#: Steps after which the registered envs are truncated (the core's default ``max_ticks``, 2400).
PARKING_MAX_EPISODE_STEPS: int = json.loads(default_config_json())["max_ticks"]

if "adapark/Parking-v0" not in registry:
    register(
        id="adapark/Parking-v0",
        entry_point="adapark.envs.parking:ParkingEnv",
        vector_entry_point="adapark.envs.vector:ParkingVectorEnv",
        max_episode_steps=PARKING_MAX_EPISODE_STEPS,
    )
if "adapark/InitialK-v0" not in registry:
    register(
        id="adapark/InitialK-v0",
        # Every episode is one step by construction: no TimeLimit, so that a parked or
        # collided episode reads terminated and not also truncated.
        entry_point="adapark.envs.initial_k:InitialKEnv",
        vector_entry_point="adapark.envs.vector:InitialKVectorEnv",
    )
