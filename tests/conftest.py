"""Shared fixtures of the Python tests."""

import os

import pytest

os.environ.setdefault("MPLBACKEND", "Agg")


@pytest.fixture(scope="session")
def stacked_delta_k_model(tmp_path_factory):
    """A seconds-long ``delta_k`` PPO run with ``frame_stack`` 3: the path of its ``m.zip``."""
    from adapark import train

    out = tmp_path_factory.mktemp("stacked")
    cfg = train.load_config(
        None,
        {
            "name": "m",
            "kind": "delta_k",
            "timesteps": 256,
            "num_envs": 4,
            "scenarios": ["random"],
            "eval_freq": 0,
            "checkpoint_freq": 0,
            "frame_stack": 3,
            "out_dir": str(out),
            "progress_bar": False,
            "hyperparams": {"n_steps": 32, "batch_size": 64},
        },
    )
    train.train(cfg)
    return out / "m.zip"
