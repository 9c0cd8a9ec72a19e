"""``ParkingVecEnv``: a stable-baselines3 ``VecEnv`` over the native vector env.

It uses the vector env's public interface only (``guard``, ``reset_lanes``, ``step``,
``episode_seeds``, ``ended_metrics``, ``lane_vehicle``, ``set_vehicle``, ``set_planner``,
``render_lane``, ``native``).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium.vector import AutoresetMode
from stable_baselines3.common.vec_env.base_vec_env import (
    VecEnv,
    VecEnvIndices,
    VecEnvObs,
    VecEnvStepReturn,
)

from adapark._adapark import OUTCOME_NAMES, CallOrderError, InvalidConfigError
from adapark.envs.vector import InitialKVectorEnv, NativeVectorEnv, ParkingVectorEnv

_PARKED = OUTCOME_NAMES.index("parked")

_VECTOR_ENVS: dict[str, type[NativeVectorEnv]] = {
    "adapark/Parking-v0": ParkingVectorEnv,
    "adapark/InitialK-v0": InitialKVectorEnv,
}

#: Attributes ``get_attr``/``set_attr`` know per lane; others are read from the vector env.
SETTABLE_ATTRS = ("vehicle", "planner")
#: Methods ``env_method`` calls per lane.
LANE_METHODS = ("render", "lane_info", "metrics", "set_vehicle", "get_wrapper_attr")


class ParkingVecEnv(VecEnv):
    """``adapark/Parking-v0`` (or ``env_id="adapark/InitialK-v0"``) as a stable-baselines3
    ``VecEnv`` of ``num_envs`` lanes of one native batch.

    Keywords are those of the env (``action_mode``, ``scenario``, ``vehicle``, ``reverse``,
    ``sensor_noise``, ``ticks_per_step``, ``planner``, ``eta_max``, ``reward``, ``config``,
    ``render_mode``
    — ``"rgb_array"`` only — and ``frame_size``), plus ``max_episode_steps`` (the
    registration's by default: 2400 for ``Parking-v0``, none for ``InitialK-v0``).

    As SB3's ``DummyVecEnv`` does, ``step_wait`` resets ended lanes itself; the info of an
    ended lane holds ``terminal_observation``, ``TimeLimit.truncated`` (truncated and not
    terminated), ``outcome`` (``"parked"``, ``"collision"``, ``"timeout"``), ``is_success``
    (parked: what ``EvalCallback`` logs as ``eval/success_rate``) and the core's
    ``metrics``; the infos of running lanes are empty. ``reset_infos[i]`` holds the core's
    ``episode_seed`` of lane ``i``'s episode. ``seed(s)`` seeds lane ``i`` with ``s + i`` at the
    next ``reset()``, so lane ``i`` runs the episodes of ``gymnasium.make(env_id)`` reset with
    ``seed=s + i`` and then without a seed.

    ``get_attr``/``set_attr``: ``"vehicle"`` per lane (any value of the ``vehicle`` keyword; from
    the lane's next episode) and ``"planner"`` (all lanes; from the next ``reset()``); other
    attributes are read from the native vector env (``observation_space`` and ``action_space``
    are the single-lane spaces). ``env_method``: ``render``, ``lane_info``, ``metrics``,
    ``set_vehicle(vehicle)`` and ``get_wrapper_attr(name)``, per lane.

    One VecEnv serves one thread at a time: a call made while another thread is inside one
    (``reset``, ``step``, ``step_wait``, ``render``, ``set_attr``, ``env_method``, ``close``)
    raises ``CallOrderError`` and changes nothing.
    """

    def __init__(
        self,
        num_envs: int = 1,
        *,
        env_id: str = "adapark/Parking-v0",
        max_episode_steps: int | str | None = "registered",
        **kwargs: Any,
    ) -> None:
        if env_id not in _VECTOR_ENVS:
            raise InvalidConfigError(
                f"env_id must be one of {sorted(_VECTOR_ENVS)}, got {env_id!r}"
            )
        if max_episode_steps == "registered":
            max_episode_steps = gym.spec(env_id).max_episode_steps
        self.env_id = env_id
        self.venv: NativeVectorEnv = _VECTOR_ENVS[env_id](
            num_envs,
            max_episode_steps=max_episode_steps,
            autoreset_mode=AutoresetMode.SAME_STEP,
            **kwargs,
        )
        super().__init__(
            self.venv.num_envs, self.venv.single_observation_space, self.venv.single_action_space
        )
        self._actions: np.ndarray | None = None

    # -- VecEnv API -----------------------------------------------------------------------

    def reset(self) -> VecEnvObs:
        with self.venv.guard:
            return self._reset()

    def _reset(self) -> VecEnvObs:
        vehicles = None
        if any(self._options):
            unknown = {k for o in self._options for k in o} - {"vehicle"}
            if unknown:
                raise InvalidConfigError(f"unknown reset options {sorted(unknown)}; use 'vehicle'")
            vehicles = [o.get("vehicle") for o in self._options]
        obs = self.venv.reset_lanes(list(self._seeds), vehicles)
        self.reset_infos = [{"episode_seed": int(s)} for s in self.venv.episode_seeds]
        self._reset_seeds()
        self._reset_options()
        return obs

    def step(self, actions: np.ndarray) -> VecEnvStepReturn:
        """``step_async`` and ``step_wait`` under the env's lock, so that another thread cannot
        come between them."""
        with self.venv.guard:
            self.step_async(actions)
            return self.step_wait()

    def step_async(self, actions: np.ndarray) -> None:
        with self.venv.guard:
            self._actions = actions

    def step_wait(self) -> VecEnvStepReturn:
        with self.venv.guard:
            return self._step_wait()

    def _step_wait(self) -> VecEnvStepReturn:
        if self._actions is None:
            raise CallOrderError("call step_async() before step_wait()")
        obs, rewards, terminated, truncated, infos = self.venv.step(self._actions)
        self._actions = None
        dones = terminated | truncated
        lane_infos: list[dict[str, Any]] = [{} for _ in range(self.num_envs)]
        if dones.any():
            final_obs = infos["final_obs"]
            outcomes = infos["final_info"]["outcome"]
            seeds = infos["episode_seed"]
            ended = self.venv.ended_metrics
            for i in np.flatnonzero(dones).tolist():
                lane_infos[i] = {
                    "terminal_observation": final_obs[i],
                    "TimeLimit.truncated": bool(truncated[i] and not terminated[i]),
                    "outcome": OUTCOME_NAMES[outcomes[i]],
                    "is_success": bool(outcomes[i] == _PARKED),
                    "metrics": ended.get(i, {}),
                }
                self.reset_infos[i] = {"episode_seed": int(seeds[i])}
        return obs, rewards.astype(np.float32), dones, lane_infos

    def close(self) -> None:
        with self.venv.guard:
            self.venv.close()

    def get_images(self) -> Sequence[np.ndarray | None]:
        if self.render_mode != "rgb_array":
            return [None] * self.num_envs
        with self.venv.guard:
            return [self.venv.render_lane(i) for i in range(self.num_envs)]

    def _lanes(self, indices: VecEnvIndices) -> list[int]:
        lanes = [int(i) for i in self._get_indices(indices)]
        if any(not 0 <= i < self.num_envs for i in lanes):
            raise IndexError(f"indices {lanes} out of range for {self.num_envs} lanes")
        return lanes

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        lanes = self._lanes(indices)
        if attr_name == "vehicle":
            return [self.venv.lane_vehicle(i) for i in lanes]
        if attr_name == "observation_space":
            value: Any = self.venv.single_observation_space
        elif attr_name == "action_space":
            value = self.venv.single_action_space
        elif hasattr(self.venv, attr_name) and not attr_name.startswith("_"):
            value = getattr(self.venv, attr_name)
        else:
            raise AttributeError(f"{type(self).__name__} lanes have no attribute {attr_name!r}")
        return [value] * len(lanes)

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        with self.venv.guard:
            self._set_attr(attr_name, value, indices)

    def _set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices) -> None:
        lanes = self._lanes(indices)
        if attr_name == "vehicle":
            self.venv.set_vehicle(value, lanes)
        elif attr_name == "planner":
            if sorted(set(lanes)) != list(range(self.num_envs)):
                raise InvalidConfigError("planner is set for every lane at once (indices=None)")
            self.venv.set_planner(value)
        else:
            raise AttributeError(
                f"{type(self).__name__} can set {SETTABLE_ATTRS} on its lanes, not {attr_name!r}"
            )

    def env_method(
        self,
        method_name: str,
        *method_args: Any,
        indices: VecEnvIndices = None,
        **method_kwargs: Any,
    ) -> list[Any]:
        with self.venv.guard:
            return self._env_method(method_name, method_args, indices, method_kwargs)

    def _env_method(
        self,
        method_name: str,
        method_args: tuple[Any, ...],
        indices: VecEnvIndices,
        method_kwargs: dict[str, Any],
    ) -> list[Any]:
        lanes = self._lanes(indices)
        native = self.venv.native
        if method_name == "render":
            return [self.venv.render_lane(i) for i in lanes]
        if method_name == "lane_info":
            return [native.lane_info(i) for i in lanes]
        if method_name == "metrics":
            return [native.metrics(i) for i in lanes]
        if method_name == "set_vehicle":
            self.venv.set_vehicle(*method_args, lanes=lanes, **method_kwargs)
            return [None] * len(lanes)
        if method_name == "get_wrapper_attr":
            return [self.get_attr(*method_args, indices=i)[0] for i in lanes]
        raise AttributeError(
            f"{type(self).__name__} lanes have the methods {LANE_METHODS}, not {method_name!r}"
        )

    def env_is_wrapped(
        self, wrapper_class: type[gym.Wrapper], indices: VecEnvIndices = None
    ) -> list[bool]:
        return [False] * len(self._lanes(indices))

    @property
    def native(self) -> Any:
        """The native batch under this VecEnv (``adapark.NativeBatch``)."""
        return self.venv.native
