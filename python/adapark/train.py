"""``adapark train``: stable-baselines3 training on the native VecEnv, repeatable from a config.

A run is described by a :class:`TrainConfig` (JSON or TOML file, command-line overrides on
top) and writes into ``out_dir``::

    NAME.zip, NAME.vecnormalize.pkl   the model and its observation statistics
    NAME.json                         the config, the exact command, seed, commit, versions,
                                      wall time and the evaluation curve (provenance)
    NAME.curve.csv                    evaluation curve: timesteps, mean return, success rate
    eval/evaluations.npz, best/       EvalCallback's log and best model
    checkpoints/                      periodic checkpoints
    tb/                               TensorBoard logs (when tensorboard is installed)

The training env is a :class:`ConcatVecEnv` of ``adapark.sb3.ParkingVecEnv`` batches, one per
scenario × direction, with vehicles drawn per episode (domain randomisation), under
``VecMonitor`` and ``VecNormalize``. The agent acts in [-1, 1]; :class:`UnitActionVecEnv` maps
that affinely onto the env's action box (PPO's Gaussian and SAC's tanh both want it; the
raw η box is [0, 0.01] m²). :func:`adapark.policy.load_policy` undoes both for inference.

Torch threads: on a 2-vCPU machine torch's default of one thread per core makes small-MLP
training about 20× slower than one thread (PPO CartPole measured on this project's machine:
120 vs 2,417 timesteps/s), so ``torch_threads`` defaults to 1.
"""

from __future__ import annotations

import argparse
import copy
import csv
import dataclasses
import json
import os
import platform
import shlex
import subprocess
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import stable_baselines3
import torch
from stable_baselines3 import PPO, SAC
from stable_baselines3.common.callbacks import CallbackList, CheckpointCallback, EvalCallback
from stable_baselines3.common.vec_env import VecMonitor, VecNormalize
from stable_baselines3.common.vec_env.base_vec_env import (
    VecEnv,
    VecEnvIndices,
    VecEnvObs,
    VecEnvStepReturn,
    VecEnvWrapper,
)

from adapark import _adapark
from adapark._adapark import InvalidConfigError
from adapark.sb3 import ParkingVecEnv

#: Scenario generator of the training suite (and of ``adapark bench``'s "random" suite):
#: the core's GeneratorConfig defaults (solvable by construction: a 3 m corridor past every
#: obstacle, the start and the slot's approach clear).
TRAIN_GENERATOR: dict[str, Any] = {}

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

KINDS = ("eta", "delta_k", "steer", "initial_k")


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
    #: Vehicles: ``"presets"`` (uniform over the presets each episode), a list of preset names
    #: or ``[L, W]`` pairs, or ``{"length_m": [lo, hi], "width_m": [lo, hi], "count": n}``
    #: (n sizes drawn once from the seed).
    vehicles: Any = "presets"
    #: Standard deviation of the range noise of the sensors, metres.
    sensor_noise: float = 0.0
    #: Control ticks of 0.05 s per step (``Parking-v0`` only).
    ticks_per_step: int = 1
    #: Upper bound of η actions, m² (None: the env's default, 5 × DEFAULT_ETA).
    eta_max: float | None = None
    #: Normalise observations and rewards with VecNormalize.
    normalize: bool = True
    #: The agent acts in [-1, 1], mapped onto the action box.
    rescale_actions: bool = True
    #: Overrides of the algorithm's hyperparameters (see DEFAULT_HYPERPARAMS).
    hyperparams: dict[str, Any] = field(default_factory=dict)
    #: Evaluate every this many environment steps (0: never).
    eval_freq: int = 50_000
    #: Episodes per evaluation, and the lanes of the evaluation env.
    n_eval_episodes: int = 64
    eval_envs: int = 32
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
        for name in ("timesteps", "num_envs", "torch_threads", "ticks_per_step", "eval_envs"):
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
        if not self.name or "/" in self.name:
            raise bad("name", f"must be a plain file name, got {self.name!r}")

    def to_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


def load_config(path: str | Path | None, overrides: dict[str, Any] | None = None) -> TrainConfig:
    """A :class:`TrainConfig` from a JSON or TOML file (fields default), then ``overrides``."""
    data: dict[str, Any] = {}
    if path is not None:
        p = Path(path)
        try:
            text = p.read_text()
        except OSError as e:
            raise InvalidConfigError(f"train config {str(p)!r}: {e.strerror}") from None
        try:
            if p.suffix == ".toml":
                data = _toml_loads(text)
            else:
                data = json.loads(text)
        except ValueError as e:
            raise InvalidConfigError(f"train config {str(p)!r}: {e}") from None
        if not isinstance(data, dict):
            raise InvalidConfigError(f"train config {str(p)!r}: must be a table/object")
    data.update({k: v for k, v in (overrides or {}).items() if v is not None})
    known = {f.name for f in dataclasses.fields(TrainConfig)}
    unknown = sorted(set(data) - known)
    if unknown:
        raise InvalidConfigError(f"train config: unknown fields {unknown}; known: {sorted(known)}")
    config = TrainConfig(**data)
    if path is not None and "out_dir" not in data:
        config.out_dir = str(Path("runs") / config.name)
    config.validate()
    return config


def _toml_loads(text: str) -> dict[str, Any]:
    try:
        import tomllib
    except ModuleNotFoundError:  # Python 3.10
        try:
            import tomli as tomllib  # type: ignore[no-redef]
        except ModuleNotFoundError as e:
            raise InvalidConfigError("TOML configs need Python >= 3.11 or tomli") from e
    return tomllib.loads(text)


# -- VecEnv plumbing -----------------------------------------------------------------------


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
    infos of ended lanes gain ``is_success`` (parked), which ``EvalCallback`` logs."""

    def __init__(self, venv: VecEnv) -> None:
        box = venv.action_space
        self.low = np.asarray(box.low, dtype=np.float32)
        self.high = np.asarray(box.high, dtype=np.float32)
        unit = gym.spaces.Box(-1.0, 1.0, shape=box.shape, dtype=np.float32)
        super().__init__(venv, action_space=unit)

    def reset(self) -> VecEnvObs:
        return self.venv.reset()

    def step_async(self, actions: np.ndarray) -> None:
        a = np.clip(np.asarray(actions, dtype=np.float32), -1.0, 1.0)
        self.venv.step_async(self.low + (a + 1.0) * 0.5 * (self.high - self.low))

    def step_wait(self) -> VecEnvStepReturn:
        obs, rewards, dones, infos = self.venv.step_wait()
        for i in np.flatnonzero(dones):
            infos[i]["is_success"] = infos[i].get("outcome") == "parked"
        return obs, rewards, dones, infos


class SeededEvalCallback(EvalCallback):
    """``EvalCallback`` on the same episodes every time: the eval env is re-seeded first."""

    def __init__(self, eval_env: VecEnv, seed: int, **kwargs: Any) -> None:
        super().__init__(eval_env, **kwargs)
        self.eval_seed = seed

    def _on_step(self) -> bool:
        if self.eval_freq > 0 and self.n_calls % self.eval_freq == 0:
            self.eval_env.seed(self.eval_seed)
        return super()._on_step()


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
        rng = np.random.default_rng(seed)
        lengths = rng.uniform(l_lo, l_hi, count)
        widths = rng.uniform(w_lo, w_hi, count)
        return [
            (round(float(a), 3), round(float(b), 3)) for a, b in zip(lengths, widths, strict=True)
        ]
    if isinstance(spec, list) and spec:
        return [v if isinstance(v, str) else (float(v[0]), float(v[1])) for v in spec]
    raise InvalidConfigError(
        f"train config: vehicles must be 'presets', a list or a dict, got {spec!r}"
    )


def _scenario_arg(scenario: Any, generator: dict[str, Any]) -> Any:
    return dict(generator) if scenario == "random" else scenario


def env_kwargs(config: TrainConfig) -> dict[str, Any]:
    """Keywords shared by every batch of the run (scenario and direction vary per batch)."""
    kw: dict[str, Any] = {"sensor_noise": float(config.sensor_noise)}
    if config.eta_max is not None:
        kw["eta_max"] = float(config.eta_max)
    if config.kind != "initial_k":
        kw["action_mode"] = config.kind
        kw["ticks_per_step"] = config.ticks_per_step
    return kw


def build_vec_env(config: TrainConfig, num_envs: int, seed: int) -> Any:
    """The run's env: one ParkingVecEnv per scenario × direction, concatenated, with actions
    in [-1, 1] (if ``rescale_actions``) and a VecMonitor; seeded with ``seed``."""
    env_id = "adapark/InitialK-v0" if config.kind == "initial_k" else "adapark/Parking-v0"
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
            env_id=env_id,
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


def _git_commit() -> str | None:
    here = Path(__file__).resolve().parent
    try:
        out = subprocess.run(
            ["git", "-C", str(here), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            timeout=10,
            check=True,
        )
        dirty = subprocess.run(
            ["git", "-C", str(here), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            timeout=10,
            check=True,
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() + ("-dirty" if dirty.stdout.strip() else "")


def train(config: TrainConfig, command: Sequence[str] | None = None) -> dict[str, Any]:
    """Trains as ``config`` says; returns the provenance written to ``NAME.json``."""
    config.validate()
    commit = _git_commit()
    torch.set_num_threads(config.torch_threads)
    out = Path(config.out_dir)
    out.mkdir(parents=True, exist_ok=True)

    train_env = build_vec_env(config, config.num_envs, config.seed)
    eval_env = build_vec_env(config, config.eval_envs, config.eval_seed)
    if config.normalize:
        train_env = VecNormalize(train_env, norm_obs=True, norm_reward=True, clip_obs=10.0)
        eval_env = VecNormalize(eval_env, training=False, norm_obs=True, norm_reward=False)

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
            **hyper,
        )
    except TypeError as e:
        raise InvalidConfigError(f"train config: hyperparams: {e}") from None

    callbacks: list[Any] = []
    n = train_env.num_envs
    if config.eval_freq > 0:
        callbacks.append(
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
        callbacks.append(
            CheckpointCallback(
                max(1, config.checkpoint_freq // n),
                str(out / "checkpoints"),
                name_prefix=config.name,
                save_vecnormalize=config.normalize,
            )
        )
    progress = bool(config.progress_bar) and _has_progress_deps()
    started = time.perf_counter()
    model.learn(config.timesteps, callback=CallbackList(callbacks), progress_bar=progress)
    wall_s = time.perf_counter() - started

    stem = out / config.name
    model.save(str(stem) + ".zip")
    if config.normalize:
        train_env.save(str(stem) + ".vecnormalize.pkl")
    curve = _curve(out / "eval" / "evaluations.npz")
    _write_curve(Path(str(stem) + ".curve.csv"), curve)
    provenance = {
        "format": "adapark-model/1",
        "name": config.name,
        "kind": config.kind,
        "algo": config.algo,
        "env_id": "adapark/InitialK-v0" if config.kind == "initial_k" else "adapark/Parking-v0",
        "env_kwargs": env_kwargs(config),
        "rescale_actions": config.rescale_actions,
        "config": config.to_dict(),
        "hyperparams": hyper,
        "command": shlex.join(command) if command is not None else None,
        "seed": config.seed,
        "commit": commit,
        "timesteps": int(model.num_timesteps),
        "wall_time_s": round(wall_s, 1),
        "timesteps_per_s": round(model.num_timesteps / wall_s, 1) if wall_s > 0 else None,
        "torch_threads": config.torch_threads,
        "machine": {"cpus": os.cpu_count(), "platform": platform.platform()},
        "versions": {
            "adapark": _adapark.__version__,
            "stable_baselines3": stable_baselines3.__version__,
            "torch": torch.__version__,
            "python": platform.python_version(),
        },
        "curve": curve,
    }
    Path(str(stem) + ".json").write_text(json.dumps(provenance, indent=2) + "\n")
    train_env.close()
    eval_env.close()
    return provenance


def _has_progress_deps() -> bool:
    try:
        import rich  # noqa: F401
        import tqdm  # noqa: F401
    except ImportError:
        return False
    return True


def _curve(npz: Path) -> list[dict[str, float]]:
    if not npz.is_file():
        return []
    data = np.load(npz)
    rows = []
    for i, t in enumerate(data["timesteps"]):
        row = {"timesteps": int(t), "mean_return": float(np.mean(data["results"][i]))}
        if "successes" in data and i < len(data["successes"]):
            row["success_rate"] = float(np.mean(data["successes"][i]))
        rows.append(row)
    return rows


def _write_curve(path: Path, curve: list[dict[str, float]]) -> None:
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["timesteps", "mean_return", "success_rate"])
        w.writeheader()
        for row in curve:
            w.writerow(row)


def run_cli(args: argparse.Namespace) -> int:
    """``adapark train``: trains and prints where the model went."""
    overrides = {
        k: getattr(args, k)
        for k in (
            "name",
            "kind",
            "algo",
            "timesteps",
            "num_envs",
            "seed",
            "torch_threads",
            "eval_freq",
            "checkpoint_freq",
            "out_dir",
            "progress_bar",
        )
    }
    config = load_config(args.config, overrides)
    provenance = train(config, command=["adapark", *getattr(args, "argv", sys.argv[1:])])
    stem = Path(config.out_dir) / config.name
    last = provenance["curve"][-1] if provenance["curve"] else {}
    print(
        f"trained {config.algo} ({config.kind}) for {provenance['timesteps']} steps in "
        f"{provenance['wall_time_s']:.0f} s ({provenance['timesteps_per_s']} steps/s): "
        f"{stem}.zip"
        + (
            f"; last evaluation: success {last['success_rate']:.2f}"
            if "success_rate" in last
            else ""
        )
    )
    return 0
