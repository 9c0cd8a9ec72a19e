"""Shared fixtures of the Python tests."""

import os
from typing import Any

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")


def _tiny_delta_k(out_dir, **fields: Any):
    """A seconds-long ``delta_k`` PPO run's config writing into ``out_dir``."""
    from adapark import train

    return train.load_config(
        None,
        {
            "name": "m",
            "kind": "delta_k",
            "timesteps": 256,
            "num_envs": 4,
            "scenarios": ["random"],
            "eval_freq": 128,
            "n_eval_episodes": 4,
            "eval_envs": 4,
            "checkpoint_freq": 128,
            "out_dir": str(out_dir),
            "progress_bar": False,
            "hyperparams": {"n_steps": 32, "batch_size": 64},
            **fields,
        },
    )


@pytest.fixture(scope="session")
def tiny_delta_k():
    """``tiny_delta_k(out_dir, **fields)``: a seconds-long ``delta_k`` PPO run's config."""
    return _tiny_delta_k


@pytest.fixture(scope="session")
def stacked_delta_k_model(tmp_path_factory):
    """A seconds-long ``delta_k`` PPO run with ``frame_stack`` 3: the path of its ``m.zip``."""
    from adapark import train

    out = tmp_path_factory.mktemp("stacked")
    train.train(_tiny_delta_k(out, eval_freq=0, checkpoint_freq=0, frame_stack=3))
    return out / "m.zip"
