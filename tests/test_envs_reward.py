"""The ``reward`` keyword of the envs: presets, weights, defaults, errors and ``is_success``."""

import json

import adapark
import gymnasium as gym
import numpy as np
import pytest
from adapark import InvalidConfigError

ETA = adapark.DEFAULT_ETA
PAPER_K = np.array([1.0, 1.0, 1.0, ETA, ETA, ETA], dtype=np.float32)
RANDOM = {"scenario": "random", "vehicle": "random"}


def initial_k_batch(n, seed=0, **kwargs):
    """One step of ``n`` InitialK-v0 lanes with the paper's planner: rewards, outcome codes,
    terminal observations, terms."""
    env = gym.make_vec("adapark/InitialK-v0", num_envs=n, autoreset_mode="SameStep", **kwargs)
    env.reset(seed=seed)
    _, rewards, _, _, info = env.step(np.tile(PAPER_K, (n, 1)))
    final = info["final_info"]
    env.close()
    return rewards, final["outcome"], np.stack(info["final_obs"]), final["reward_terms"]


def test_presets_come_from_the_core():
    assert adapark.REWARD_PRESETS["success"] == {
        "progress": 0.0,
        "clearance": 0.0,
        "time": 0.0,
        "success": 1.0,
        "collision": 0.0,
    }
    assert adapark.REWARD_PRESETS["shaped"] == json.loads(adapark.default_config_json())["reward"]
    assert set(adapark.REWARD_PRESETS["shaped"]) == set(adapark.REWARD_TERM_NAMES)


def test_initial_k_defaults_to_success_and_its_mean_return_is_the_parked_rate():
    rewards, outcomes, obs, terms = initial_k_batch(96, **RANDOM)
    parked = outcomes == adapark.OUTCOME_NAMES.index("parked")
    assert 0 < parked.sum() < len(parked), "the batch has both outcomes"
    assert np.array_equal(rewards, parked.astype(np.float64))
    assert rewards.mean() == parked.mean()
    assert np.array_equal(terms["success"], parked.astype(np.float64))
    for name in ("progress", "clearance", "time", "collision"):
        assert not np.any(terms[name])
    # The reward leaves the episodes alone: the shaped run ends in the same states.
    shaped, outcomes2, obs2, _ = initial_k_batch(96, reward="shaped", **RANDOM)
    assert np.array_equal(outcomes, outcomes2) and np.array_equal(obs, obs2)
    assert not np.array_equal(shaped, rewards)
    # ...whose return is not ordered like parking: some parks score below some failures.
    assert shaped[parked].min() < shaped[~parked].max()


def test_parking_keeps_the_shaped_default_bit_for_bit():
    def rollout(**kwargs):
        env = gym.make("adapark/Parking-v0", scenario="paper-static", vehicle="i20", **kwargs)
        env.reset(seed=2)
        out = []
        for _ in range(300):
            obs, r, term, trunc, info = env.step([ETA] * 3)
            out.append((obs.tobytes(), r, tuple(info["reward_terms"].values())))
            if term or trunc:
                break
        return out

    default = rollout()
    assert default == rollout(reward="shaped")
    assert default == rollout(config={"reward": adapark.REWARD_PRESETS["shaped"]})
    assert any(r != 0.0 for _, r, _ in default)


@pytest.mark.parametrize("reverse", [False, True])
def test_parking_success_reward_is_one_on_the_tick_that_parks(reverse):
    env = gym.make(
        "adapark/Parking-v0",
        scenario="paper-static",
        vehicle="range-rover",
        reverse=reverse,
        reward="success",
    )
    env.reset(seed=0)
    total, steps = 0.0, 0
    while True:
        _, r, term, trunc, info = env.step([ETA] * 3)
        steps += 1
        if term or trunc:
            break
        assert r == 0.0 and "is_success" not in info
    total += r
    assert info["is_success"] == (info["outcome"] == "parked")
    assert total == float(info["is_success"])
    assert steps > 10


def test_is_success_at_the_end_of_initial_k_episodes():
    env = gym.make("adapark/InitialK-v0", scenario="paper-static", vehicle="i20")
    _, reset_info = env.reset(seed=0)
    assert "is_success" not in reset_info
    _, r, _, _, info = env.step(PAPER_K)
    assert info["is_success"] is (info["outcome"] == "parked")
    assert r == float(info["is_success"])


def test_weights_dict_leaves_out_terms_at_zero():
    rewards, outcomes, _, terms = initial_k_batch(
        48, reward={"success": 2.0, "collision": 0.5}, **RANDOM
    )
    parked = outcomes == adapark.OUTCOME_NAMES.index("parked")
    collided = outcomes == adapark.OUTCOME_NAMES.index("collision")
    assert np.array_equal(rewards, 2.0 * parked - 0.5 * collided)
    assert not np.any(terms["progress"]) and not np.any(terms["time"])


def test_legacy_config_reward_overrides_the_shaped_weights():
    base, _, _, _ = initial_k_batch(16, reward="shaped", **RANDOM)
    rewards, _, _, terms = initial_k_batch(16, config={"reward": {"time": 0.0}}, **RANDOM)
    assert not np.any(terms["time"]) and np.any(terms["progress"])
    assert np.all(rewards >= base - 1e-9)


@pytest.mark.parametrize(
    ("reward", "message"),
    [
        ("sparse", r"reward must be one of \['shaped', 'success'\]"),
        (3, "reward must be one of"),
        ({"bonus": 1.0}, r"reward: unknown weights \['bonus'\]"),
        ({"success": -1.0}, r"reward\.success must be a finite number >= 0"),
        ({"time": float("nan")}, r"reward\.time must be a finite number"),
        ({"success": True}, r"reward\.success must be a finite number"),
        ({"success": "1"}, r"reward\.success"),
    ],
)
@pytest.mark.parametrize("env_id", ["adapark/Parking-v0", "adapark/InitialK-v0"])
def test_bad_rewards_name_the_field(env_id, reward, message):
    with pytest.raises(InvalidConfigError, match=message):
        gym.make(env_id, reward=reward)
    with pytest.raises(InvalidConfigError, match=message):
        gym.make_vec(env_id, num_envs=2, reward=reward)


def test_reward_and_config_reward_together_are_an_error():
    with pytest.raises(InvalidConfigError, match=r"reward and config\['reward'\]"):
        gym.make("adapark/Parking-v0", reward="success", config={"reward": {"time": 0.0}})


def test_sb3_vec_env_infos_hold_is_success():
    pytest.importorskip("stable_baselines3")
    from adapark.sb3 import ParkingVecEnv

    env = ParkingVecEnv(8, env_id="adapark/InitialK-v0", **RANDOM)
    env.seed(5)
    env.reset()
    _, rewards, dones, infos = env.step(np.tile(PAPER_K, (8, 1)))
    assert dones.all()
    for r, info in zip(rewards, infos, strict=True):
        assert info["is_success"] == (info["outcome"] == "parked")
        assert r == float(info["is_success"])
    env.close()
