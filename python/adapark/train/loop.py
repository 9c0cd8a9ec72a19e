"""The training loop: the run's VecEnv, the model, its callbacks, and the files it writes."""

from __future__ import annotations

import contextlib
import copy
import json
import time
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

import torch
from stable_baselines3 import PPO, SAC
from stable_baselines3.common.callbacks import BaseCallback, CallbackList, CheckpointCallback
from stable_baselines3.common.vec_env import VecFrameStack, VecMonitor, VecNormalize

from adapark._adapark import InvalidConfigError
from adapark.sb3 import ConcatVecEnv, ParkingVecEnv, SeededEvalCallback, UnitActionVecEnv
from adapark.train.config import (
    DEFAULT_HYPERPARAMS,
    TrainConfig,
    activation_class,
    env_id,
    env_kwargs,
    vehicle_choices,
)
from adapark.train.provenance import git_commit, provenance, read_curve, write_curve


def _scenario_arg(scenario: Any, generator: dict[str, Any]) -> Any:
    return dict(generator) if scenario == "random" else scenario


def build_vec_env(config: TrainConfig, num_envs: int, seed: int) -> Any:
    """The run's env: one ParkingVecEnv per scenario × direction, concatenated, with actions
    in [-1, 1] (if ``rescale_actions``) and a VecMonitor; seeded with ``seed``."""
    groups = [(s, d) for s in config.scenarios for d in config.directions]
    per = [
        num_envs // len(groups) + (1 if i < num_envs % len(groups) else 0)
        for i in range(len(groups))
    ]
    vehicles = vehicle_choices(config.vehicles, config.seed)
    kw = env_kwargs(config)
    envs = [
        ParkingVecEnv(
            n,
            env_id=env_id(config.kind),
            scenario=_scenario_arg(s, config.generator),
            reverse=(d == "reverse"),
            vehicle=vehicles,
            **kw,
        )
        for (s, d), n in zip(groups, per, strict=True)
        if n > 0
    ]
    venv = ConcatVecEnv(envs) if len(envs) > 1 else envs[0]
    if config.rescale_actions:
        venv = UnitActionVecEnv(venv)
    venv = VecMonitor(venv)
    venv.seed(seed)
    return venv


def train(
    config: TrainConfig,
    command: Sequence[str] | None = None,
    callbacks: Sequence[BaseCallback] = (),
) -> dict[str, Any]:
    """Trains as ``config`` says; returns the provenance written to ``NAME.json``.

    ``callbacks`` run after the run's own (evaluation, checkpoints); the speed measurement
    (:mod:`adapark.train.speed`) adds its timed checkpoints there."""
    config.validate()
    commit = git_commit()
    torch.set_num_threads(config.torch_threads)
    out = Path(config.out_dir)
    out.mkdir(parents=True, exist_ok=True)

    train_env = build_vec_env(config, config.num_envs, config.seed)
    eval_env = build_vec_env(config, config.eval_envs, config.eval_seed)
    norm: VecNormalize | None = None
    if config.normalize:
        train_env = norm = VecNormalize(train_env, norm_obs=True, norm_reward=True, clip_obs=10.0)
        eval_env = VecNormalize(eval_env, training=False, norm_obs=True, norm_reward=False)
    if config.frame_stack > 1:
        # Stacked after VecNormalize, as rl-zoo3 does: the statistics stay those of one
        # observation (NAME.vecnormalize.pkl as without stacking), and the zeros that pad an
        # episode's first steps are the mean observation. The eval env is stacked the same way
        # (EvalCallback syncs the statistics along both wrapper chains).
        train_env = VecFrameStack(train_env, config.frame_stack)
        eval_env = VecFrameStack(eval_env, config.frame_stack)

    hyper = copy.deepcopy(DEFAULT_HYPERPARAMS[config.algo])
    hyper.update(copy.deepcopy(config.hyperparams))
    try:
        import tensorboard  # noqa: F401

        tb_log: str | None = str(out / "tb")
    except ImportError:
        tb_log = None
    cls = {"ppo": PPO, "sac": SAC}[config.algo]
    try:
        model = cls(
            "MlpPolicy",
            train_env,
            seed=config.seed,
            verbose=0,
            device="cpu",
            tensorboard_log=tb_log,
            **_model_hyperparams(hyper),
        )
    except TypeError as e:
        raise InvalidConfigError(f"train config: hyperparams: {e}") from None

    own: list[Any] = []
    n = train_env.num_envs
    if config.eval_freq > 0:
        own.append(
            SeededEvalCallback(
                eval_env,
                config.eval_seed,
                n_eval_episodes=config.n_eval_episodes,
                eval_freq=max(1, config.eval_freq // n),
                log_path=str(out / "eval"),
                best_model_save_path=str(out / "best"),
                deterministic=True,
                verbose=0,
            )
        )
    if config.checkpoint_freq > 0:
        own.append(
            CheckpointCallback(
                max(1, config.checkpoint_freq // n),
                str(out / "checkpoints"),
                name_prefix=config.name,
                save_vecnormalize=config.normalize,
            )
        )
    progress = bool(config.progress_bar) and _has_progress_deps()
    started = time.perf_counter()
    with _unchecked_distributions():
        model.learn(
            config.timesteps, callback=CallbackList([*own, *callbacks]), progress_bar=progress
        )
    wall_s = time.perf_counter() - started

    stem = out / config.name
    model.save(str(stem) + ".zip")
    if norm is not None:
        norm.save(str(stem) + ".vecnormalize.pkl")
    curve = read_curve(out / "eval" / "evaluations.npz")
    write_curve(Path(str(stem) + ".curve.csv"), curve)
    record = provenance(
        config,
        hyperparams=hyper,
        command=command,
        commit=commit,
        timesteps=int(model.num_timesteps),
        wall_s=wall_s,
        curve=curve,
    )
    Path(str(stem) + ".json").write_text(json.dumps(record, indent=2) + "\n")
    train_env.close()
    eval_env.close()
    return record


def _model_hyperparams(hyper: dict[str, Any]) -> dict[str, Any]:
    """``hyper`` as the model takes it: an activation named in ``policy_kwargs`` (the
    config's and the record's JSON) becomes its torch module."""
    policy_kwargs = hyper.get("policy_kwargs")
    if not isinstance(policy_kwargs, dict) or "activation_fn" not in policy_kwargs:
        return hyper
    name = policy_kwargs["activation_fn"]
    return {**hyper, "policy_kwargs": {**policy_kwargs, "activation_fn": activation_class(name)}}


@contextlib.contextmanager
def _unchecked_distributions() -> Iterator[None]:
    """torch.distributions without the argument checks while training: the Gaussian of every
    rollout step and minibatch checked its mean and scale, 15-20 % of the learner's time on
    this project's machine (docs/experiments/training-speed.md); the numbers are the same. A
    NaN action still fails, in the env's action check."""
    checked = torch.distributions.Distribution._validate_args
    torch.distributions.Distribution.set_default_validate_args(False)
    try:
        yield
    finally:
        torch.distributions.Distribution.set_default_validate_args(checked)


def _has_progress_deps() -> bool:
    try:
        import rich  # noqa: F401
        import tqdm  # noqa: F401
    except ImportError:
        return False
    return True
