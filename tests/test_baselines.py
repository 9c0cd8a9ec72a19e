"""The paper's planners behind an SB3-style predict."""

import adapark
import gymnasium as gym
import numpy as np
import pytest
from adapark.baselines import (
    BASELINES,
    DimensionAwarePlanner,
    PaperAdaptivePlanner,
    StaticPlanner,
)


def run(policy, scenario, vehicle, seed=0, reverse=False):
    env = gym.make("adapark/Parking-v0", **policy.env_kwargs, scenario=scenario, vehicle=vehicle,
                   reverse=reverse)  # fmt: skip
    obs, _ = env.reset(seed=seed)
    while True:
        action, state = policy.predict(obs, deterministic=True)
        assert state is None
        obs, _, terminated, truncated, info = env.step(action)
        if terminated or truncated:
            return info


def test_predict_shapes():
    p = PaperAdaptivePlanner()
    a, _ = p.predict(np.zeros(adapark.OBS_SIZE, np.float32))
    assert a.shape == (3,) and np.allclose(a, adapark.DEFAULT_ETA)
    a, _ = p.predict(np.zeros((5, adapark.OBS_SIZE), np.float32), episode_start=np.ones(5))
    assert a.shape == (5, 3)
    with pytest.raises(adapark.InvalidActionError):
        p.predict(np.zeros(3))
    with pytest.raises(adapark.InvalidConfigError):
        PaperAdaptivePlanner(eta=-1.0)
    assert np.all(StaticPlanner().predict(np.zeros(26))[0] == 0)


def test_env_kwargs_name_the_variant():
    assert StaticPlanner().env_kwargs == {"action_mode": "eta", "planner": "static"}
    assert DimensionAwarePlanner().env_kwargs["planner"] == "dimension-aware"
    assert PaperAdaptivePlanner(0.001).env_kwargs["planner"] == "adaptive"
    assert set(BASELINES) == {"static", "dimension-aware", "adaptive"}


@pytest.mark.parametrize("name", ["static", "dimension-aware", "adaptive"])
def test_baselines_reproduce_the_core_planner(name):
    """Each baseline through the env gives the episode of the core's planner variant."""
    policy = BASELINES[name]()
    info = run(policy, "paper-narrow", "golf")
    ref = adapark.simulate("paper-narrow", "golf", f'{{"planner": {{"variant": "{name}"}}}}', 0)
    assert info["outcome"] == ref["outcome"]
    if name != "adaptive":  # no float32 rounding of η when η = 0
        assert info["metrics"] == ref["metrics"]


def test_reverse_parking_baseline_parks_on_empty():
    info = run(PaperAdaptivePlanner(), "empty", "range-rover", reverse=True)
    assert info["outcome"] == "parked"
