"""Reusable stable-baselines3 callbacks."""

from __future__ import annotations

from typing import Any

from stable_baselines3.common.callbacks import EvalCallback
from stable_baselines3.common.vec_env.base_vec_env import VecEnv


class SeededEvalCallback(EvalCallback):
    """``EvalCallback`` on the same episodes every time: the eval env is re-seeded first.

    It also evaluates the untrained policy before the first step (``timesteps`` 0 in the log),
    so that a curve shows where training started from. That evaluation draws nothing from the
    training's random streams (deterministic actions on the eval env's own seeds), so the
    training itself is unchanged by it.
    """

    def __init__(self, eval_env: VecEnv, seed: int, **kwargs: Any) -> None:
        super().__init__(eval_env, **kwargs)
        self.eval_seed = seed

    def _on_training_start(self) -> None:
        super()._on_training_start()
        if self.eval_freq > 0 and self.n_calls == 0:
            # n_calls is 0 before the first step: _on_step's test of the frequency passes.
            self._on_step()

    def _on_step(self) -> bool:
        if self.eval_freq > 0 and self.n_calls % self.eval_freq == 0:
            self.eval_env.seed(self.eval_seed)
        return super()._on_step()
