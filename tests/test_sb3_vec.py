"""adapark.sb3.ParkingVecEnv: SB3's VecEnv contract, equality with DummyVecEnv, training."""

import adapark
import gymnasium as gym
import numpy as np
import pytest
import torch
from adapark.sb3 import ParkingVecEnv
from stable_baselines3 import PPO
from stable_baselines3.common.callbacks import EvalCallback
from stable_baselines3.common.vec_env import DummyVecEnv, VecEnv, VecMonitor, VecNormalize

VEHICLES = ["city", "i20", "golf", "camry", "range-rover"]
VARIED = {"scenario": "random", "vehicle": VEHICLES, "sensor_noise": 0.05}


def test_is_an_sb3_vec_env_with_single_lane_spaces():
    env = ParkingVecEnv(4, action_mode="steer")
    assert isinstance(env, VecEnv) and env.num_envs == 4
    single = gym.make("adapark/Parking-v0", action_mode="steer")
    assert env.observation_space == single.observation_space
    assert env.action_space == single.action_space
    assert env.render_mode is None and env.venv.max_episode_steps == 2400
    obs = env.reset()
    assert obs.shape == (4, adapark.OBS_SIZE) and obs.dtype == np.float32
    assert all("episode_seed" in info for info in env.reset_infos)


@pytest.mark.parametrize(
    ("env_id", "steps"), [("adapark/Parking-v0", 200), ("adapark/InitialK-v0", 5)]
)
def test_lanes_equal_dummy_vec_env_of_single_envs(env_id, steps):
    kwargs = dict(VARIED)
    if env_id.endswith("Parking-v0"):
        kwargs["max_episode_steps"] = 70
    n = 4
    ours = ParkingVecEnv(n, env_id=env_id, **kwargs)
    ref = DummyVecEnv([lambda: gym.make(env_id, **kwargs)] * n)
    ours.seed(21)
    ref.seed(21)
    assert np.array_equal(ours.reset(), ref.reset())
    space = ours.action_space
    rng = np.random.default_rng(4)
    ended = truncations = 0
    for _ in range(steps):
        a = rng.uniform(space.low, space.high, size=(n, *space.shape)).astype(np.float32)
        o1, r1, d1, i1 = ours.step(a)
        o2, r2, d2, i2 = ref.step(a)
        assert np.array_equal(o1, o2) and np.array_equal(r1, r2) and np.array_equal(d1, d2)
        assert r1.dtype == r2.dtype == np.float32
        for lane in np.flatnonzero(d1):
            ended += 1
            assert np.array_equal(
                i1[lane]["terminal_observation"], i2[lane]["terminal_observation"]
            )
            assert i1[lane]["TimeLimit.truncated"] == i2[lane]["TimeLimit.truncated"]
            truncations += i1[lane]["TimeLimit.truncated"]
            assert i1[lane]["outcome"] in ("parked", "collision", "timeout")
            assert i1[lane]["metrics"]["steps"] > 0
        assert all(not info for lane, info in enumerate(i1) if not d1[lane])
    assert ended >= 2 * n
    if env_id.endswith("Parking-v0"):
        assert truncations > 0


def test_get_set_attr_and_env_method():
    env = ParkingVecEnv(3, vehicle="i20")
    env.reset()
    assert env.get_attr("vehicle") == ["i20"] * 3
    env.set_attr("vehicle", "van", indices=[2])
    env.set_attr("vehicle", ["city", "golf"], indices=0)
    assert env.get_attr("vehicle") == [["city", "golf"], "i20", "van"]
    assert env.get_attr("render_mode") == [None] * 3
    assert env.get_attr("observation_space", indices=1) == [env.observation_space]
    assert env.has_attr("planner") and not env.has_attr("no_such_thing")
    obs = env.reset()
    assert obs[2, 23] == pytest.approx(5.932)
    assert env.env_method("lane_info", indices=[2])[0]["vehicle"]["name"] == "van"
    env.env_method("set_vehicle", "camry", indices=[1])
    assert env.get_attr("vehicle", indices=1) == ["camry"]
    assert env.env_method("get_wrapper_attr", "planner") == ["adaptive"] * 3
    assert env.env_is_wrapped(gym.Wrapper) == [False] * 3
    env.set_attr("planner", "static")
    env.reset()
    obs, *_ = env.step(np.full((3, 3), 0.009, np.float32))
    assert np.allclose(obs[:, 15:18], 1.0), "static keeps Ki = 1"
    with pytest.raises(AttributeError):
        env.set_attr("gravity", 1.0)
    with pytest.raises(AttributeError):
        env.env_method("fly")
    with pytest.raises(adapark.InvalidConfigError):
        env.set_attr("planner", "static", indices=[0])


def test_options_set_the_vehicle_of_the_next_reset():
    env = ParkingVecEnv(2)
    env.set_options({"vehicle": "pickup"})
    obs = env.reset()
    assert np.allclose(obs[:, 23], 5.885)
    assert np.allclose(env.reset()[:, 23], 3.996), "options apply to one reset"


def test_render_images():
    env = ParkingVecEnv(2, render_mode="rgb_array", frame_size=(64, 64))
    env.reset()
    assert [img.shape for img in env.get_images()] == [(64, 64, 3)] * 2
    assert env.render().shape[-1] == 3


def test_ppo_trains_under_vec_normalize_with_eval_callback(tmp_path):
    torch.set_num_threads(1)
    # Truncated at 100 steps so that VecMonitor sees episodes end within the
    # 256 steps per lane of this run, whatever the planner's parking time.
    short = dict(VARIED, max_episode_steps=100)
    env = VecNormalize(VecMonitor(ParkingVecEnv(8, **short)))
    eval_env = VecNormalize(VecMonitor(ParkingVecEnv(2, **short)), training=False)
    callback = EvalCallback(
        eval_env, eval_freq=128, n_eval_episodes=2, log_path=str(tmp_path), verbose=0
    )
    model = PPO("MlpPolicy", env, n_steps=128, batch_size=256, n_epochs=2, seed=0, device="cpu")
    model.learn(total_timesteps=2048, callback=callback)
    assert model.num_timesteps >= 2048
    assert callback.evaluations_results, "EvalCallback evaluated"
    assert len(model.ep_info_buffer) > 0, "VecMonitor saw episodes end"
    params = torch.nn.utils.parameters_to_vector(model.policy.parameters())
    assert torch.isfinite(params).all()
    obs = env.reset()
    action, _ = model.predict(obs, deterministic=True)
    assert action.shape == (8, 3) and np.all(np.isfinite(action))
