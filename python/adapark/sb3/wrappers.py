"""Reusable stable-baselines3 VecEnv wrappers: several VecEnvs as one, and actions in [-1, 1]."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import (
    VecEnv,
    VecEnvIndices,
    VecEnvObs,
    VecEnvStepReturn,
    VecEnvWrapper,
)

from adapark._adapark import InvalidConfigError
from adapark._rescale import from_unit


class ConcatVecEnv(VecEnv):
    """Several stable-baselines3 VecEnvs with the same spaces as one: the lanes of ``envs[0]``,
    then of ``envs[1]``... ``seed(s)`` seeds lane i (counted over all of them) with ``s + i``."""

    def __init__(self, envs: Sequence[VecEnv]) -> None:
        if not envs:
            raise InvalidConfigError("ConcatVecEnv needs at least one VecEnv")
        first = envs[0]
        for e in envs[1:]:
            if e.observation_space != first.observation_space:
                raise InvalidConfigError("ConcatVecEnv: the observation spaces differ")
            if e.action_space != first.action_space:
                raise InvalidConfigError("ConcatVecEnv: the action spaces differ")
        self.envs = list(envs)
        self._offsets = [0, *np.cumsum([e.num_envs for e in envs]).tolist()]
        super().__init__(self._offsets[-1], first.observation_space, first.action_space)

    def _split(self, indices: VecEnvIndices) -> list[tuple[VecEnv, list[int]]]:
        lanes = list(self._get_indices(indices))
        out = []
        for j, e in enumerate(self.envs):
            lo, hi = self._offsets[j], self._offsets[j + 1]
            mine = [i - lo for i in lanes if lo <= i < hi]
            if mine:
                out.append((e, mine))
        return out

    def seed(self, seed: int | None = None) -> Sequence[int | None]:
        seeds = super().seed(seed)
        for j, e in enumerate(self.envs):
            e.seed(int(seeds[self._offsets[j]]))
        return seeds

    def reset(self) -> VecEnvObs:
        for j, e in enumerate(self.envs):
            options = self._options[self._offsets[j] : self._offsets[j + 1]]
            if any(options):
                e.set_options(options)
        obs = np.concatenate([e.reset() for e in self.envs])
        self.reset_infos = [info for e in self.envs for info in e.reset_infos]
        self._reset_seeds()
        self._reset_options()
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        for j, e in enumerate(self.envs):
            e.step_async(actions[self._offsets[j] : self._offsets[j + 1]])

    def step_wait(self) -> VecEnvStepReturn:
        results = [e.step_wait() for e in self.envs]
        obs = np.concatenate([r[0] for r in results])
        rewards = np.concatenate([r[1] for r in results])
        dones = np.concatenate([r[2] for r in results])
        return obs, rewards, dones, [info for r in results for info in r[3]]

    def close(self) -> None:
        for e in self.envs:
            e.close()

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        return [v for e, lanes in self._split(indices) for v in e.get_attr(attr_name, lanes)]

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        for e, lanes in self._split(indices):
            e.set_attr(attr_name, value, lanes)

    def env_method(
        self,
        method_name: str,
        *method_args: Any,
        indices: VecEnvIndices = None,
        **method_kwargs: Any,
    ) -> list[Any]:
        return [
            v
            for e, lanes in self._split(indices)
            for v in e.env_method(method_name, *method_args, indices=lanes, **method_kwargs)
        ]

    def env_is_wrapped(
        self, wrapper_class: type[gym.Wrapper], indices: VecEnvIndices = None
    ) -> list[bool]:
        return [
            v for e, lanes in self._split(indices) for v in e.env_is_wrapped(wrapper_class, lanes)
        ]

    def get_images(self) -> Sequence[np.ndarray | None]:
        return [image for e in self.envs for image in e.get_images()]


class UnitActionVecEnv(VecEnvWrapper):
    """The agent acts in [-1, 1]^n, mapped affinely onto the wrapped env's action box; the
    infos of ended lanes hold ``is_success`` (parked), which ``EvalCallback`` logs (set here
    from ``outcome`` when the wrapped VecEnv did not set it)."""

    def __init__(self, venv: VecEnv) -> None:
        box = venv.action_space
        self.low = np.asarray(box.low, dtype=np.float32)
        self.high = np.asarray(box.high, dtype=np.float32)
        unit = gym.spaces.Box(-1.0, 1.0, shape=box.shape, dtype=np.float32)
        super().__init__(venv, action_space=unit)

    def reset(self) -> VecEnvObs:
        return self.venv.reset()

    def step_async(self, actions: np.ndarray) -> None:
        self.venv.step_async(from_unit(actions, self.low, self.high))

    def step_wait(self) -> VecEnvStepReturn:
        obs, rewards, dones, infos = self.venv.step_wait()
        for i in np.flatnonzero(dones):
            infos[i].setdefault("is_success", infos[i].get("outcome") == "parked")
        return obs, rewards, dones, infos
