"""The training-speed measurement's parts (``adapark.train.speed``); no timed asserts."""

import json
from pathlib import Path

import pytest
import torch
from adapark import policy, train
from adapark.sb3 import SeededEvalCallback
from adapark.train.speed import (
    TimedCheckpoints,
    env_alone,
    eval_success,
    learner_flops_per_step,
    matmul_gflops,
    timed_evaluations,
)


def test_timed_checkpoints_load_and_evaluate(tmp_path, tiny_delta_k):
    """Checkpoints at the start, every ``every`` steps and at the end, each loadable by
    ``load_policy`` with its wall time; the training restores torch's argument checks."""
    config = tiny_delta_k(tmp_path / "run", eval_freq=0, checkpoint_freq=0, timesteps=1024)
    timed = TimedCheckpoints(tmp_path / "timed", 512, config)
    checked = torch.distributions.Distribution._validate_args
    record = train.train(config, callbacks=[timed])
    assert torch.distributions.Distribution._validate_args == checked
    steps = [r["timesteps"] for r in timed.rows]
    assert steps[0] == 0 and steps[-1] == record["timesteps"] and steps == sorted(set(steps))
    walls = [r["wall_s"] for r in timed.rows]
    assert walls == sorted(walls) and walls[0] >= 0
    last = timed.rows[-1]["path"]
    meta = json.loads(Path(last[: -len(".zip")] + ".json").read_text())
    assert meta["timesteps"] == record["timesteps"] and meta["kind"] == "delta_k"
    assert policy.load_policy(last).kind == "delta_k"
    assert 0.0 <= eval_success(last, config) <= 1.0


def test_timed_evaluations_count_the_runs_evaluations(tmp_path, tiny_delta_k):
    """The evaluations at 0, 128 and 256 steps are counted with the seconds they took, and
    the callback is itself again afterwards."""
    config = tiny_delta_k(tmp_path, eval_freq=128, checkpoint_freq=0, timesteps=256)
    original = SeededEvalCallback._on_step
    with timed_evaluations() as spent:
        record = train.train(config)
    assert SeededEvalCallback._on_step is original
    assert spent["evaluations"] == len(record["curve"]) == 3
    assert spent["seconds"] > 0.0


def test_env_alone_and_matmul_give_rates(tiny_delta_k, tmp_path):
    config = tiny_delta_k(tmp_path)
    assert env_alone(config, 64)["env_steps_per_s"] > 0
    assert matmul_gflops(64, seconds=0.05) > 0


def test_learner_flops_count_every_linear_layer():
    net = torch.nn.Sequential(torch.nn.Linear(26, 64), torch.nn.Tanh(), torch.nn.Linear(64, 3))
    forward = 2 * (26 * 64 + 64 * 3)
    assert learner_flops_per_step(net, 5) == pytest.approx(forward * 16)
