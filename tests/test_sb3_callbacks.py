"""``adapark.sb3.callbacks``: evaluations on the same episodes every time."""

import numpy as np
import torch
from adapark.sb3 import ParkingVecEnv, SeededEvalCallback
from stable_baselines3 import PPO


def test_every_evaluation_runs_the_same_episodes(tmp_path):
    torch.set_num_threads(1)
    kwargs = {"scenario": "random", "vehicle": "random", "max_episode_steps": 8}
    eval_env = ParkingVecEnv(2, **kwargs)
    callback = SeededEvalCallback(
        eval_env, seed=11, eval_freq=16, n_eval_episodes=4, log_path=str(tmp_path), verbose=0
    )
    # A learning rate of 0 keeps the policy fixed, so evaluations differ only by their episodes.
    model = PPO(
        "MlpPolicy",
        ParkingVecEnv(2, **kwargs),
        n_steps=16,
        batch_size=32,
        n_epochs=1,
        learning_rate=0.0,
        seed=0,
        device="cpu",
    )
    model.learn(64, callback=callback)
    results = np.asarray(callback.evaluations_results)
    assert len(results) >= 2
    for later in results[1:]:
        np.testing.assert_array_equal(later, results[0])
    # Without the re-seeding, the second evaluation would run new episodes.
    eval_env.seed(11)
    first = eval_env.reset()
    eval_env.reset()
    assert not np.array_equal(eval_env.reset(), first)


def _ppo(kwargs, seed=0):
    return PPO(
        "MlpPolicy",
        ParkingVecEnv(2, **kwargs),
        n_steps=16,
        batch_size=32,
        n_epochs=1,
        seed=seed,
        device="cpu",
    )


def test_the_untrained_policy_is_evaluated_first_and_training_is_unchanged(tmp_path):
    """The log starts with an evaluation at step 0; training with the callback gives the same
    weights as training without it."""
    torch.set_num_threads(1)
    kwargs = {"scenario": "random", "vehicle": "random", "max_episode_steps": 8}
    callback = SeededEvalCallback(
        ParkingVecEnv(2, **kwargs),
        seed=11,
        eval_freq=16,
        n_eval_episodes=4,
        log_path=str(tmp_path),
        verbose=0,
    )
    with_eval = _ppo(kwargs)
    with_eval.learn(64, callback=callback)
    assert callback.evaluations_timesteps[0] == 0
    assert callback.evaluations_timesteps[1:] == [32, 64]
    without = _ppo(kwargs)
    without.learn(64)
    for a, b in zip(
        with_eval.policy.state_dict().values(), without.policy.state_dict().values(), strict=True
    ):
        assert torch.equal(a, b)
