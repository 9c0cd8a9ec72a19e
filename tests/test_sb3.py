"""stable-baselines3 on the environments."""

import adapark  # noqa: F401  (registers the envs)
import gymnasium as gym
import numpy as np
import pytest
import torch
from stable_baselines3 import PPO
from stable_baselines3.common.env_checker import check_env


@pytest.mark.parametrize("mode", ["eta", "delta_k", "steer"])
def test_sb3_check_env_parking(mode):
    check_env(gym.make("adapark/Parking-v0", action_mode=mode).unwrapped, warn=True)


def test_sb3_check_env_initial_k():
    check_env(gym.make("adapark/InitialK-v0").unwrapped, warn=True)


def test_short_ppo_run_learns_without_error():
    torch.set_num_threads(1)
    env = gym.make("adapark/Parking-v0", action_mode="eta", scenario="random", vehicle="random")
    model = PPO("MlpPolicy", env, n_steps=512, batch_size=128, n_epochs=2, seed=0, device="cpu")
    model.learn(total_timesteps=2048)
    assert model.num_timesteps >= 2048
    obs, _ = env.reset(seed=0)
    action, _ = model.predict(obs, deterministic=True)
    assert action.shape == (3,) and np.all(np.isfinite(action))
    params = torch.nn.utils.parameters_to_vector(model.policy.parameters())
    assert torch.isfinite(params).all()
