"""The configuration of a training run: :class:`TrainConfig`, from a JSON or TOML file."""

from __future__ import annotations

import dataclasses
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from adapark import _config, policy
from adapark._adapark import InvalidConfigError
from adapark._config import TRAIN_GENERATOR
from adapark._files import read_table
from adapark._sizes import random_sizes

#: Hyperparameters per algorithm unless the config says otherwise.
DEFAULT_HYPERPARAMS: dict[str, dict[str, Any]] = {
    "ppo": {
        "n_steps": 128,
        "batch_size": 1024,
        "n_epochs": 5,
        "learning_rate": 3e-4,
        "gamma": 0.995,
        "gae_lambda": 0.95,
        "clip_range": 0.2,
        "ent_coef": 0.0,
        "policy_kwargs": {"net_arch": [64, 64]},
    },
    "sac": {
        "learning_rate": 3e-4,
        "buffer_size": 200_000,
        "batch_size": 256,
        "learning_starts": 2_000,
        "train_freq": 8,
        "gradient_steps": 1,
        "gamma": 0.995,
        "policy_kwargs": {"net_arch": [64, 64]},
    },
}

#: Activation functions of the policy and value MLPs that a config can name, as
#: ``hyperparams.policy_kwargs.activation_fn``; the torch
#: module is put in when the model is built (:func:`activation_class`), the name is recorded.
#: SB3's defaults: tanh for PPO, ReLU for SAC.
ACTIVATIONS = {"tanh": "Tanh", "relu": "ReLU"}

#: What the agent can control (``kind``): the kinds of :data:`adapark.policy.KINDS`.
KINDS = tuple(policy.KINDS)


def env_id(kind: str) -> str:
    """The id of the env a model of ``kind`` acts in."""
    return policy.KINDS[kind][0]


@dataclass
class TrainConfig:
    """Everything a training run depends on; saved beside the model so it can be repeated."""

    #: Name of the run: the model is ``out_dir/NAME.zip``.
    name: str = "learned_eta"
    #: What the agent controls: ``"eta"``, ``"delta_k"``, ``"steer"`` (``Parking-v0``) or
    #: ``"initial_k"`` (``InitialK-v0``).
    kind: str = "eta"
    #: ``"ppo"`` or ``"sac"``.
    algo: str = "ppo"
    #: Environment steps to train for.
    timesteps: int = 1_000_000
    #: Lanes of the training env in all (split evenly over scenarios × directions).
    num_envs: int = 64
    #: Seed of the lanes, the policy initialisation and the vehicle draws.
    seed: int = 0
    #: torch threads (1 is much faster for small MLPs on 2 vCPUs; see the module docs).
    torch_threads: int = 1
    #: Scenarios: embedded names, ``"random"`` (the generator below) or generator dicts.
    scenarios: list[Any] = field(default_factory=lambda: ["random"])
    #: Generator of ``"random"`` (GeneratorConfig fields; {} = the core's defaults).
    generator: dict[str, Any] = field(default_factory=lambda: dict(TRAIN_GENERATOR))
    #: Directions: ``"forward"`` and/or ``"reverse"``.
    directions: list[str] = field(default_factory=lambda: ["forward", "reverse"])
    #: Vehicles: ``"presets"`` (uniform over the presets each episode), a list of preset names,
    #: ``[L, W]`` pairs or dicts of vehicle fields (as the envs' ``vehicle`` keyword), or
    #: ``{"length_m": [lo, hi], "width_m": [lo, hi], "count": n}`` (n sizes drawn once from the
    #: seed).
    vehicles: Any = "presets"
    #: Standard deviation of the range noise of the sensors, metres.
    sensor_noise: float = 0.0
    #: Control ticks of 0.05 s per step (``Parking-v0`` only).
    ticks_per_step: int = 1
    #: Upper bound of η actions, m² (None: the env's default, 5 × DEFAULT_ETA).
    eta_max: float | None = None
    #: Reward: a preset (``"shaped"``, ``"success"``), a dict of weights, or None for the
    #: env's default (``"shaped"`` for ``Parking-v0``, ``"success"`` for ``InitialK-v0``).
    reward: str | dict[str, float] | None = None
    #: Normalise observations and rewards with VecNormalize.
    normalize: bool = True
    #: The agent acts in [-1, 1], mapped onto the action box.
    rescale_actions: bool = True
    #: The agent sees its last this many observations, oldest first (SB3's ``VecFrameStack``
    #: over the normalised observations, zeros before an episode's first; 1: the current one
    #: only). ``Parking-v0`` kinds only.
    frame_stack: int = 1
    #: Overrides of the algorithm's hyperparameters (see DEFAULT_HYPERPARAMS).
    hyperparams: dict[str, Any] = field(default_factory=dict)
    #: Evaluate every this many environment steps (0: never).
    eval_freq: int = 50_000
    #: Episodes per evaluation (the same ones each time), and the lanes of the evaluation env.
    #: 512 episodes put a 95 % interval of about ±4 points on a success rate near 60 %.
    n_eval_episodes: int = 512
    eval_envs: int = 64
    #: Seed of the evaluation episodes (the same episodes at every evaluation).
    eval_seed: int = 1_000_000
    #: Save a checkpoint every this many environment steps (0: never).
    checkpoint_freq: int = 250_000
    #: Directory of the run's files.
    out_dir: str = "runs/learned_eta"
    #: Show a progress bar (tqdm and rich).
    progress_bar: bool = True

    def validate(self) -> None:
        """Raises InvalidConfigError naming the first bad field."""

        def bad(name: str, why: str) -> InvalidConfigError:
            return InvalidConfigError(f"train config: {name} {why}")

        if self.kind not in KINDS:
            raise bad("kind", f"must be one of {KINDS}, got {self.kind!r}")
        if self.algo not in DEFAULT_HYPERPARAMS:
            raise bad("algo", f"must be one of {sorted(DEFAULT_HYPERPARAMS)}, got {self.algo!r}")
        for name in (
            "timesteps",
            "num_envs",
            "torch_threads",
            "ticks_per_step",
            "eval_envs",
            "frame_stack",
        ):
            value = getattr(self, name)
            if not isinstance(value, int) or isinstance(value, bool) or value < 1:
                raise bad(name, f"must be an integer >= 1, got {value!r}")
        for name in ("eval_freq", "checkpoint_freq", "n_eval_episodes", "seed", "eval_seed"):
            value = getattr(self, name)
            if not isinstance(value, int) or isinstance(value, bool) or value < 0:
                raise bad(name, f"must be an integer >= 0, got {value!r}")
        if not isinstance(self.scenarios, list) or not self.scenarios:
            raise bad("scenarios", f"must be a non-empty list, got {self.scenarios!r}")
        for name in ("generator", "hyperparams"):
            if not isinstance(getattr(self, name), dict):
                raise bad(name, f"must be a table/object, got {getattr(self, name)!r}")
        policy_kwargs = self.hyperparams.get("policy_kwargs", {})
        if not isinstance(policy_kwargs, dict):
            raise bad("hyperparams.policy_kwargs", f"must be a table/object, got {policy_kwargs!r}")
        activation = policy_kwargs.get("activation_fn", "tanh")
        if activation not in ACTIVATIONS:
            raise bad(
                "hyperparams.policy_kwargs.activation_fn",
                f"must be one of {sorted(ACTIVATIONS)}, got {activation!r}",
            )
        if not isinstance(self.directions, list):
            raise bad("directions", f"must be a list, got {self.directions!r}")
        if not self.directions or any(d not in ("forward", "reverse") for d in self.directions):
            raise bad("directions", f"must be 'forward' and/or 'reverse', got {self.directions!r}")
        groups = len(self.scenarios) * len(self.directions)
        if self.num_envs < groups:
            raise bad("num_envs", f"must be at least scenarios × directions = {groups}")
        if not (isinstance(self.sensor_noise, int | float) and 0.0 <= self.sensor_noise < 1.0):
            raise bad("sensor_noise", f"must be in [0, 1) metres, got {self.sensor_noise!r}")
        if self.kind == "initial_k" and self.ticks_per_step != 1:
            raise bad("ticks_per_step", "does not apply to initial_k")
        if self.kind == "initial_k" and self.frame_stack != 1:
            raise bad("frame_stack", "does not apply to initial_k (one step per episode)")
        if self.reward is not None:
            _config.reward_weights(self.reward, what="train config: reward")
        if not self.name or "/" in self.name:
            raise bad("name", f"must be a plain file name, got {self.name!r}")

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


def load_config(path: str | Path | None, overrides: dict[str, Any] | None = None) -> TrainConfig:
    """A :class:`TrainConfig` from a JSON or TOML file (fields default), then ``overrides``.

    ``parking``, the parking controller of configs written before v0.2.0, is accepted as
    ``"planned"`` (deprecated and ignored: the planned manoeuvre is the only controller) and
    refused as ``"reactive"`` (the controller removed in v0.2.0)."""
    data: dict[str, Any] = read_table(path, "train config") if path is not None else {}
    data.update({k: v for k, v in (overrides or {}).items() if v is not None})
    if "parking" in data:
        _drop_parking(data.pop("parking"))
    known = {f.name for f in dataclasses.fields(TrainConfig)}
    unknown = sorted(set(data) - known)
    if unknown:
        raise InvalidConfigError(f"train config: unknown fields {unknown}; known: {sorted(known)}")
    config = TrainConfig(**data)
    if path is not None and "out_dir" not in data:
        config.out_dir = str(Path("runs") / config.name)
    config.validate()
    return config


def _drop_parking(value: Any) -> None:
    """Checks the ``parking`` of a config written before v0.2.0 (see :func:`load_config`)."""
    if value == "reactive":
        raise InvalidConfigError(
            "train config: parking: the reactive parking controller was removed in v0.2.0 "
            "(the planned manoeuvre is the only one): leave parking out, or check out v0.1.0 "
            "to train on the reactive controller"
        )
    if value != "planned":
        raise InvalidConfigError(
            'train config: parking must be "planned" (deprecated: the only parking controller '
            f"since v0.2.0) or absent, got {value!r}"
        )
    warnings.warn(
        'train config: parking is deprecated and ignored ("planned" is the only parking '
        "controller since v0.2.0); leave it out",
        DeprecationWarning,
        stacklevel=3,
    )


def activation_class(name: str) -> Any:
    """The torch module of an activation named in :data:`ACTIVATIONS`."""
    import torch

    return getattr(torch.nn, ACTIVATIONS[name])


def vehicle_choices(spec: Any, seed: int) -> Any:
    """The ``vehicle`` keyword of the envs for the config's ``vehicles``."""
    if spec == "presets":
        return "random"
    if isinstance(spec, dict):
        try:
            (l_lo, l_hi), (w_lo, w_hi) = spec["length_m"], spec["width_m"]
            count = int(spec.get("count", 64))
        except (KeyError, TypeError, ValueError) as e:
            raise InvalidConfigError(
                'train config: vehicles dict needs "length_m": [lo, hi], "width_m": [lo, hi] '
                f'and optionally "count", got {spec!r}'
            ) from e
        return random_sizes(count, ((l_lo, l_hi), (w_lo, w_hi)), seed)
    if isinstance(spec, list) and spec:
        # A dict in the list is a vehicle given by its fields (the envs' ``vehicle`` keyword).
        return [v if isinstance(v, str | Mapping) else (float(v[0]), float(v[1])) for v in spec]
    raise InvalidConfigError(
        f"train config: vehicles must be 'presets', a list or a dict, got {spec!r}"
    )


def env_kwargs(config: TrainConfig) -> dict[str, Any]:
    """Keywords shared by every batch of the run (scenario and direction vary per batch)."""
    kw: dict[str, Any] = {"sensor_noise": float(config.sensor_noise)}
    if config.eta_max is not None:
        kw["eta_max"] = float(config.eta_max)
    if config.reward is not None:
        kw["reward"] = config.reward
    if config.kind != "initial_k":
        kw["action_mode"] = config.kind
        kw["ticks_per_step"] = config.ticks_per_step
    return kw
