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

The training env is an :class:`adapark.sb3.ConcatVecEnv` of ``adapark.sb3.ParkingVecEnv``
batches, one per scenario × direction, with vehicles drawn per episode (domain randomisation),
under ``VecMonitor`` and ``VecNormalize`` (and ``VecFrameStack`` over that with
``frame_stack`` > 1). The agent acts in [-1, 1];
:class:`adapark.sb3.UnitActionVecEnv` maps
that affinely onto the env's action box (PPO's Gaussian and SAC's tanh both want it; the
raw η box is [0, 0.01] m²). :func:`adapark.policy.load_policy` undoes both for inference,
and stacks the observations as in training.

Torch threads: on a 2-vCPU machine torch's default of one thread per core makes small-MLP
training about 20× slower than one thread (PPO CartPole measured on this project's machine:
120 vs 2,417 timesteps/s), so ``torch_threads`` defaults to 1.

Seeds: ``adapark train --config FILE --seeds 0-4`` trains every seed (two at a time on two
cores, or as Ray tasks), benches them on the validation suite, held-out and unseen and keeps
the one best on validation (:mod:`~adapark.train.seeds`).

The package: :mod:`~adapark.train.config` (:class:`TrainConfig`, loading and validating it),
:mod:`~adapark.train.provenance` (what a run records beside its model),
:mod:`~adapark.train.loop` (the env and the training loop), :mod:`~adapark.train.seeds` (a
recipe over seeds), :mod:`~adapark.train.evaluate` (models on bench suites, through ``adapark
bench``), :mod:`~adapark.train.speed` (the parts of ``training/speed.py``'s measurement) and
:mod:`~adapark.train.cli`.
"""

from adapark.sb3 import ConcatVecEnv, SeededEvalCallback, UnitActionVecEnv
from adapark.train.cli import run_cli
from adapark.train.config import (
    DEFAULT_HYPERPARAMS,
    KINDS,
    TRAIN_GENERATOR,
    TrainConfig,
    env_kwargs,
    load_config,
    vehicle_choices,
)
from adapark.train.loop import build_vec_env, train
from adapark.train.provenance import provenance

__all__ = [
    "DEFAULT_HYPERPARAMS",
    "KINDS",
    "TRAIN_GENERATOR",
    # Moved to adapark.sb3; importable from here as before.
    "ConcatVecEnv",
    "SeededEvalCallback",
    "TrainConfig",
    "UnitActionVecEnv",
    "build_vec_env",
    "env_kwargs",
    "load_config",
    "provenance",
    "run_cli",
    "train",
    "vehicle_choices",
]
