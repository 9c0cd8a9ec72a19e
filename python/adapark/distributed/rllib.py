"""``adapark train --backend rllib``: RLlib's PPO on the native vector env, from the same
:class:`adapark.train.TrainConfig` as the stable-baselines3 trainer.

Each RLlib EnvRunner steps one native batch (Gymnasium's ``vector_entry_point`` mode, so
``gymnasium.make_vec`` returns :class:`adapark.ParkingVectorEnv`, not a ``SyncVectorEnv`` of
single envs): one runner per scenario × direction of the config, ``num_envs`` lanes in all.
RLlib normalises the actions itself (the policy acts in [-1, 1]), and ``normalize`` adds its
running mean/std filter of the observations. Evaluations run on RLlib's evaluation runner, with
the fraction of episodes that ended parked logged as ``success_rate``.

Written to ``out_dir``: ``NAME.rllib/`` (RLlib's checkpoint, ``Algorithm.from_checkpoint``
loads it), ``NAME.json`` (config, command, versions, wall time, the evaluation curve) and
``NAME.curve.csv``.
"""

from __future__ import annotations

import json
import platform
import shlex
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from adapark import _adapark
from adapark._adapark import InvalidConfigError
from adapark.distributed.cluster import connect

#: stable-baselines3 PPO hyperparameter names of the config and their RLlib names.
PPO_NAMES = {
    "learning_rate": "lr",
    "gamma": "gamma",
    "gae_lambda": "lambda_",
    "clip_range": "clip_param",
    "ent_coef": "entropy_coeff",
    "n_epochs": "num_epochs",
    "batch_size": "minibatch_size",
    "vf_coef": "vf_loss_coeff",
    "max_grad_norm": "grad_clip",
}

#: Name under which the env creator is registered with Ray Tune's registry.
ENV_NAME = "adapark-native-vector"


def _make_env(ctx: Any) -> Any:
    """The env creator: the native vector env of one scenario × direction per EnvRunner."""
    import gymnasium as gym

    import adapark  # noqa: F401  (registers the env ids on this worker)

    scenario, reverse = ctx["groups"][ctx.get("group", 0)]
    kw = dict(ctx["env_kwargs"], scenario=scenario, reverse=reverse, vehicle=ctx["vehicle"])
    if "num_envs" not in ctx:
        return gym.make(ctx["env_id"], **kw)
    return gym.make_vec(
        ctx["env_id"], num_envs=ctx["num_envs"], vectorization_mode="vector_entry_point", **kw
    )


def _callbacks() -> Any:
    from ray.rllib.callbacks.callbacks import RLlibCallback

    class ParkedRate(RLlibCallback):
        """Logs 1 for an episode that ended parked, 0 otherwise, as ``success_rate``."""

        def on_episode_end(self, *, episode: Any, metrics_logger: Any = None, **_: Any) -> None:
            info = episode.get_infos(-1)
            parked = float(isinstance(info, dict) and info.get("outcome") == "parked")
            if metrics_logger is not None:
                metrics_logger.log_value("success_rate", parked, reduce="mean")

    return ParkedRate


def ppo_config(config: Any) -> Any:
    """RLlib's ``PPOConfig`` for a :class:`adapark.train.TrainConfig`."""
    from ray.rllib.algorithms.ppo import PPOConfig
    from ray.tune.registry import register_env

    from adapark.distributed._rllib_runner import GroupEnvRunner
    from adapark.train.config import (
        DEFAULT_HYPERPARAMS,
        env_id,
        env_kwargs,
        vehicle_choices,
    )

    config.validate()
    if config.algo != "ppo":
        raise InvalidConfigError(
            f"train config: algo {config.algo!r}: the rllib backend trains PPO only"
        )
    if config.frame_stack != 1:
        raise InvalidConfigError(
            "train config: frame_stack: the rllib backend does not stack observations; "
            "use the sb3 backend"
        )
    hyper = dict(DEFAULT_HYPERPARAMS["ppo"])
    hyper.update(config.hyperparams)
    n_steps = int(hyper.pop("n_steps"))
    net_arch = hyper.pop("policy_kwargs", {}).get("net_arch", [64, 64])
    training: dict[str, Any] = {}
    for name, value in hyper.items():
        if name not in PPO_NAMES:
            raise InvalidConfigError(
                f"train config: hyperparams: {name!r} has no RLlib PPO counterpart "
                f"(known: n_steps, policy_kwargs.net_arch, {', '.join(PPO_NAMES)})"
            )
        training[PPO_NAMES[name]] = value
    groups = [(s, d == "reverse") for s in config.scenarios for d in config.directions]
    groups = [(dict(config.generator) if s == "random" else s, r) for s, r in groups]
    runners = len(groups)
    lanes = max(1, config.num_envs // runners)
    register_env(ENV_NAME, _make_env)
    env_config = {
        "groups": groups,
        "env_id": env_id(config.kind),
        "env_kwargs": env_kwargs(config),
        "vehicle": vehicle_choices(config.vehicles, config.seed),
    }
    cfg = (
        PPOConfig()
        .environment(env=ENV_NAME, env_config=env_config)
        .framework("torch")
        .env_runners(
            env_runner_cls=GroupEnvRunner,
            num_env_runners=runners,
            num_envs_per_env_runner=lanes,
            gym_env_vectorize_mode="vector_entry_point",
            rollout_fragment_length=n_steps,
            num_cpus_per_env_runner=1,
        )
        .training(train_batch_size_per_learner=n_steps * lanes * runners, **training)
        .rl_module(model_config={"fcnet_hiddens": list(net_arch)})
        .callbacks(_callbacks())
        .debugging(seed=config.seed)
    )
    if config.normalize:
        from ray.rllib.connectors.env_to_module import MeanStdFilter

        def observation_filter(env: Any = None, spaces: Any = None, device: Any = None) -> Any:
            return MeanStdFilter()

        cfg = cfg.env_runners(env_to_module_connector=observation_filter)
    if config.eval_freq > 0 and config.n_eval_episodes > 0:
        per_iter = n_steps * lanes * runners
        cfg = cfg.evaluation(
            evaluation_interval=max(1, config.eval_freq // per_iter),
            evaluation_duration=config.n_eval_episodes,
            evaluation_duration_unit="episodes",
            evaluation_num_env_runners=0,
            evaluation_config={"explore": False},
        )
    return cfg


def train_rllib(
    config: Any, address: str | None = None, command: Sequence[str] | None = None
) -> dict[str, Any]:
    """Trains as ``config`` says with RLlib's PPO; returns the provenance (``NAME.json``)."""
    import ray
    import torch

    cfg = ppo_config(config)
    connect(address)
    torch.set_num_threads(config.torch_threads)
    out = Path(config.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    algo = cfg.build_algo()
    curve: list[dict[str, float]] = []
    started = time.perf_counter()
    steps = 0
    try:
        while steps < config.timesteps:
            result = algo.train()
            steps = int(result.get("num_env_steps_sampled_lifetime", 0))
            ev = result.get("evaluation", {}).get("env_runners", {})
            if "success_rate" in ev:
                curve.append(
                    {
                        "timesteps": float(steps),
                        "mean_return": float(ev.get("episode_return_mean", float("nan"))),
                        "success_rate": float(ev["success_rate"]),
                    }
                )
        wall_s = time.perf_counter() - started
        checkpoint = algo.save_to_path(str((out / f"{config.name}.rllib").resolve()))
    finally:
        algo.stop()
    from adapark.train.provenance import write_curve

    write_curve(out / f"{config.name}.curve.csv", curve)
    prov = {
        "format": "adapark-rllib/1",
        "name": config.name,
        "kind": config.kind,
        "algo": "ppo",
        "backend": "rllib",
        "checkpoint": str(checkpoint),
        "config": config.to_dict(),
        "command": shlex.join(command) if command is not None else None,
        "seed": config.seed,
        "timesteps": steps,
        "wall_time_s": round(wall_s, 1),
        "timesteps_per_s": round(steps / wall_s, 1) if wall_s > 0 else None,
        "cluster_cpus": int(ray.cluster_resources().get("CPU", 0)),
        "versions": {
            "adapark": _adapark.__version__,
            "ray": ray.__version__,
            "torch": torch.__version__,
            "python": platform.python_version(),
        },
        "curve": curve,
    }
    (out / f"{config.name}.json").write_text(json.dumps(prov, indent=2) + "\n")
    return prov
