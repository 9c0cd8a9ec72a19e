"""How fast a recipe trains, and against what: the measurement of ``training/speed.py``.

Three rates, taken in one process so that they share the machine's mood (these shared cores
vary by 2× from hour to hour; compare ratios within a run, never rates across runs):

- training: env-steps per second of ``adapark train`` (:func:`adapark.train.train`), with
  :class:`TimedCheckpoints` saving the model every so many steps and noting the training's
  wall time at each (its own saving time left out), so that the checkpoints benched on the
  validation suite afterwards give the wall time to a success rate;
- the environment alone (:func:`env_alone`): the same lanes, wrappers and VecNormalize
  stepped with uniform random actions in [-1, 1], no learner;
- the compute limit (:func:`matmul_gflops`): float32 matrix products on one torch thread, as
  the learner runs, against the learner's floating-point work per env-step
  (:func:`learner_flops_per_step`: the rollout's forward pass and ``n_epochs`` forward and
  backward passes of the policy and value MLPs; 3× the forward's multiply-adds for forward
  plus backward).

The training's rate includes its own evaluations (a user waits for them);
:func:`timed_evaluations` gives the seconds they took, for the rate without them.
"""

from __future__ import annotations

import contextlib
import copy
import json
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import torch
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.vec_env import VecNormalize

from adapark.policy import MODEL_FORMAT
from adapark.sb3 import SeededEvalCallback
from adapark.train.config import DEFAULT_HYPERPARAMS, TrainConfig, env_id, env_kwargs


class TimedCheckpoints(BaseCallback):
    """Saves ``step_N.zip`` (with its ``.vecnormalize.pkl`` and ``.json``, so that
    :func:`adapark.policy.load_policy` and ``adapark bench`` load it) into ``directory`` at the
    start and every ``every`` env-steps; ``rows`` holds, per checkpoint, the steps and the
    training's wall time so far without the time spent saving."""

    def __init__(self, directory: str | Path, every: int, config: TrainConfig) -> None:
        super().__init__()
        self.directory = Path(directory)
        self.every = every
        self.config = config
        self.rows: list[dict[str, Any]] = []
        self._started = 0.0
        self._saving_s = 0.0
        self._next = 0

    def _on_training_start(self) -> None:
        self.directory.mkdir(parents=True, exist_ok=True)
        self._started = time.perf_counter()
        self._save()

    def _on_step(self) -> bool:
        if self.num_timesteps >= self._next:
            self._save()
        return True

    def _on_training_end(self) -> None:
        if not self.rows or self.rows[-1]["timesteps"] != self.num_timesteps:
            self._save()

    def _save(self) -> None:
        t = time.perf_counter()
        wall = t - self._started - self._saving_s
        stem = self.directory / f"step_{self.num_timesteps}"
        self.model.save(str(stem) + ".zip")
        norm = self.model.get_vec_normalize_env()
        if norm is not None:
            norm.save(str(stem) + ".vecnormalize.pkl")
        meta = {
            "format": MODEL_FORMAT,
            "name": stem.name,
            "kind": self.config.kind,
            "algo": self.config.algo,
            "env_id": env_id(self.config.kind),
            "env_kwargs": env_kwargs(self.config),
            "rescale_actions": self.config.rescale_actions,
            "frame_stack": self.config.frame_stack,
            "config": self.config.to_dict(),
            "timesteps": int(self.num_timesteps),
            "train_wall_s": round(wall, 2),
        }
        Path(str(stem) + ".json").write_text(json.dumps(meta, indent=1) + "\n")
        self.rows.append(
            {"timesteps": int(self.num_timesteps), "wall_s": wall, "path": str(stem) + ".zip"}
        )
        self._next = self.num_timesteps + self.every
        self._saving_s += time.perf_counter() - t


@contextlib.contextmanager
def timed_evaluations() -> Iterator[dict[str, float]]:
    """While open, the seconds spent in :class:`adapark.sb3.SeededEvalCallback`'s steps (its
    evaluations; the steps between them cost microseconds) add up in the yielded dict's
    ``"seconds"``, and its evaluations (those logged) are counted in ``"evaluations"``."""
    spent = {"seconds": 0.0, "evaluations": 0}
    original = SeededEvalCallback._on_step

    def on_step(callback: SeededEvalCallback) -> bool:
        t = time.perf_counter()
        logged = len(callback.evaluations_timesteps)
        try:
            return original(callback)
        finally:
            spent["seconds"] += time.perf_counter() - t
            spent["evaluations"] += len(callback.evaluations_timesteps) - logged

    SeededEvalCallback._on_step = on_step  # type: ignore[method-assign]
    try:
        yield spent
    finally:
        SeededEvalCallback._on_step = original  # type: ignore[method-assign]


def env_alone(config: TrainConfig, steps: int, seed: int = 0) -> dict[str, float]:
    """Env-steps per second of the run's training env (its lanes, wrappers and, if the config
    normalises, VecNormalize) under uniform random actions in [-1, 1], after a warm-up of 20
    steps; ``steps`` env-steps in all."""
    from adapark.train.loop import build_vec_env

    venv: Any = build_vec_env(config, config.num_envs, seed)
    if config.normalize:
        venv = VecNormalize(venv, norm_obs=True, norm_reward=True, clip_obs=10.0)
    rng = np.random.default_rng(seed)
    shape = (venv.num_envs, *venv.action_space.shape)
    pool = [rng.uniform(-1.0, 1.0, shape).astype(np.float32) for _ in range(64)]
    venv.reset()
    for i in range(20):
        venv.step(pool[i % len(pool)])
    calls = max(1, steps // venv.num_envs)
    t = time.perf_counter()
    for i in range(calls):
        venv.step(pool[i % len(pool)])
    dt = time.perf_counter() - t
    venv.close()
    return {"env_steps_per_s": calls * venv.num_envs / dt, "seconds": dt}


def matmul_gflops(n: int, k: int = 64, m: int = 64, seconds: float = 1.0) -> float:
    """GFLOP/s of float32 ``(n×k) @ (k×m)`` products on the current torch thread count."""
    a = torch.randn(n, k)
    b = torch.randn(k, m)
    for _ in range(10):
        a @ b
    reps = 0
    t = time.perf_counter()
    while time.perf_counter() - t < seconds:
        for _ in range(20):
            a @ b
        reps += 20
    dt = time.perf_counter() - t
    return 2.0 * n * k * m * reps / dt / 1e9


def learner_flops_per_step(policy: torch.nn.Module, n_epochs: int) -> float:
    """Floating-point operations of the learner per env-step: the rollout's forward pass of
    every linear layer (2 × in × out a sample) and ``n_epochs`` forward and backward passes
    (3 × the forward's). Activations, the Gaussian, Adam and the losses are left out: they
    are elementwise, cheap against the products on paper."""
    forward = sum(
        2.0 * layer.in_features * layer.out_features
        for layer in policy.modules()
        if isinstance(layer, torch.nn.Linear)
    )
    return forward * (1 + 3 * n_epochs)


def hyperparams(config: TrainConfig) -> dict[str, Any]:
    """The hyperparameters a run of ``config`` trains with (the defaults, then its own)."""
    hyper = copy.deepcopy(DEFAULT_HYPERPARAMS[config.algo])
    hyper.update(copy.deepcopy(config.hyperparams))
    return hyper


def eval_success(model_path: str | Path, config: TrainConfig) -> float:
    """Success rate of the model at ``model_path`` on the run's evaluation episodes: those of
    :class:`adapark.sb3.SeededEvalCallback` (``n_eval_episodes`` on ``eval_envs`` lanes seeded
    with ``eval_seed``, deterministic actions), with the model's own VecNormalize statistics."""
    from stable_baselines3 import PPO, SAC
    from stable_baselines3.common.evaluation import evaluate_policy

    from adapark.policy import sidecar
    from adapark.train.loop import build_vec_env

    path = Path(model_path)
    model = {"ppo": PPO, "sac": SAC}[config.algo].load(str(path), device="cpu")
    venv: Any = build_vec_env(config, config.eval_envs, config.eval_seed)
    stats = sidecar(path, ".vecnormalize.pkl")
    if stats.is_file():
        venv = VecNormalize.load(str(stats), venv)
        venv.training = False
        venv.norm_reward = False
    venv.seed(config.eval_seed)
    successes: list[bool] = []

    def on_step(local: dict[str, Any], _globals: dict[str, Any]) -> None:
        if local["done"]:
            successes.append(bool(local["info"].get("is_success", False)))

    evaluate_policy(
        model, venv, n_eval_episodes=config.n_eval_episodes, deterministic=True, callback=on_step
    )
    venv.close()
    return float(np.mean(successes)) if successes else 0.0
