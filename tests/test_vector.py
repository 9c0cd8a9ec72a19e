"""The native vector envs: Gymnasium's vector contract, autoreset and lane-for-lane equality
with single envs."""

import os
import subprocess
import sys

import adapark
import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import data_equivalence
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space, iterate

PARKING = "adapark/Parking-v0"
INITIAL_K = "adapark/InitialK-v0"
# Varied, short episodes so that lanes end (collision, parking, core timeout or TimeLimit)
# at different steps and reset several times. (Generated scenarios do not always leave room
# for the longest presets at the start, so those are left out.)
VEHICLES = ["city", "i20", "golf", "camry", "range-rover"]
VARIED = {"scenario": "random", "vehicle": VEHICLES, "sensor_noise": 0.05}


def native(env_id=PARKING, n=4, **kwargs):
    env = gym.make_vec(env_id, num_envs=n, **kwargs)
    assert type(env).__module__ == "adapark.envs.vector"
    return env


def sync(env_id=PARKING, n=4, mode=AutoresetMode.NEXT_STEP, **kwargs):
    return gym.make_vec(
        env_id,
        num_envs=n,
        vectorization_mode="sync",
        vector_kwargs={"autoreset_mode": mode},
        **kwargs,
    )


def test_make_vec_is_native_with_gymnasium_spaces():
    env = native(n=5, action_mode="delta_k")
    assert isinstance(env, VectorEnv) and isinstance(env, adapark.ParkingVectorEnv)
    single = gym.make(PARKING, action_mode="delta_k")
    assert env.single_observation_space == single.observation_space
    assert env.single_action_space == single.action_space
    assert env.observation_space == batch_space(single.observation_space, 5)
    assert env.action_space == batch_space(single.action_space, 5)
    assert env.num_envs == 5 and env.spec.id == PARKING
    assert env.metadata["autoreset_mode"] == AutoresetMode.NEXT_STEP
    assert env.max_episode_steps == adapark.PARKING_MAX_EPISODE_STEPS
    k = native(INITIAL_K, n=3)
    assert isinstance(k, adapark.InitialKVectorEnv) and k.action_space.shape == (3, 6)
    assert k.max_episode_steps is None


def test_step_returns_and_infos_follow_the_vector_contract():
    # Generated scenarios are solvable, so episodes are long: 60 ticks make every lane end.
    env = native(n=6, **VARIED, config={"max_ticks": 60})
    obs, infos = env.reset(seed=3)
    assert env.observation_space.contains(obs)
    assert infos["_episode_seed"].all() and infos["episode_seed"].dtype == np.uint64
    ended = 0
    for _ in range(150):
        obs, rewards, terminated, truncated, infos = env.step(env.action_space.sample())
        assert obs.shape == (6, adapark.OBS_SIZE) and obs.dtype == np.float32
        assert env.observation_space.contains(obs)
        assert rewards.shape == (6,) and rewards.dtype == np.float64
        assert terminated.dtype == np.bool_ and truncated.dtype == np.bool_
        terms = infos["reward_terms"]
        assert set(adapark.REWARD_TERM_NAMES) <= set(terms) and infos["_reward_terms"].all()
        total = sum(terms[name] for name in adapark.REWARD_TERM_NAMES)
        np.testing.assert_allclose(rewards, total, atol=1e-5)
        assert infos["outcome"].dtype == np.uint8 and infos["_outcome"].all()
        done = terminated | truncated
        if done.any():
            ended += int(done.sum())
            assert np.array_equal(infos["_metrics"], done)
            assert np.all(infos["outcome"][terminated] > 0)
            steps = infos["metrics"]["steps"][done]
            assert np.all(steps > 0)
            assert infos["is_success"].dtype == np.bool_
            assert np.array_equal(infos["_is_success"], done)
            parked = infos["outcome"] == adapark.OUTCOME_NAMES.index("parked")
            assert np.array_equal(infos["is_success"], parked & done)
        else:
            assert "metrics" not in infos and "is_success" not in infos
    assert ended >= 6


def test_returned_arrays_are_not_reused():
    env = native(n=3)
    obs0, _ = env.reset(seed=0)
    keep = obs0.copy()
    obs1, *_ = env.step(env.action_space.sample())
    assert np.array_equal(obs0, keep) and obs1 is not obs0
    shared = native(n=3, copy=False)
    a, _ = shared.reset(seed=0)
    b, *_ = shared.step(shared.action_space.sample())
    assert a is b


def compare_with_sync(env_id, mode, n, steps, **kwargs):
    """Steps the native vector env and a SyncVectorEnv of single envs side by side."""
    ours = native(env_id, n=n, autoreset_mode=mode, **kwargs)
    ref = sync(env_id, n=n, mode=mode, **kwargs)
    assert ours.metadata["autoreset_mode"] == mode
    o1, _ = ours.reset(seed=100)
    o2, _ = ref.reset(seed=100)
    assert np.array_equal(o1, o2)
    rng = np.random.default_rng(0)
    space = ours.single_action_space
    resets = np.zeros(n, dtype=int)
    ends = {"terminated": 0, "truncated": 0}
    for _ in range(steps):
        a = rng.uniform(space.low, space.high, size=(n, *space.shape)).astype(np.float32)
        r1 = ours.step(a)
        r2 = ref.step(a)
        for x, y in zip(r1[:4], r2[:4], strict=True):
            assert x.dtype == y.dtype and np.array_equal(x, y)
        done = r1[2] | r1[3]
        resets += done
        ends["terminated"] += int(r1[2].sum())
        ends["truncated"] += int(r1[3].sum())
        if mode == AutoresetMode.SAME_STEP and done.any():
            i1, i2 = r1[4], r2[4]
            assert np.array_equal(i1["_final_obs"], i2["_final_obs"])
            for lane in np.flatnonzero(done):
                assert np.array_equal(i1["final_obs"][lane], i2["final_obs"][lane])
            # Single envs report metrics when the core ended the episode, not on a
            # TimeLimit truncation; the native env reports them for every ended lane.
            assert np.array_equal(i1["final_info"]["_metrics"], done)
            # Single envs say is_success at every end the core made; the native env at
            # every end, the same where both do.
            if "is_success" in i2["final_info"]:
                both = i2["final_info"]["_is_success"]
                assert np.array_equal(
                    i1["final_info"]["is_success"][both], i2["final_info"]["is_success"][both]
                )
            if "metrics" in i2["final_info"]:
                core = i2["final_info"]["_metrics"]
                np.testing.assert_array_equal(
                    i1["final_info"]["metrics"]["steps"][core],
                    i2["final_info"]["metrics"]["steps"][core],
                )
    return resets, ends


@pytest.mark.parametrize("mode", [AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP])
def test_every_lane_equals_a_single_env_bit_for_bit(mode):
    # Long enough for some lanes to park (the planned manoeuvre takes some 330 ticks here) and
    # others to be truncated (the manoeuvre giving up, or the time limit), every lane ending at
    # least twice. (With 90 steps, the old limit, no episode terminated any more.)
    resets, ends = compare_with_sync(PARKING, mode, n=5, steps=800, max_episode_steps=350, **VARIED)
    assert resets.sum() >= 10 and (resets >= 2).all(), resets
    assert ends["terminated"] > 0 and ends["truncated"] > 0, ends


@pytest.mark.parametrize("mode", [AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP])
def test_initial_k_lanes_equal_single_envs(mode):
    resets, _ = compare_with_sync(INITIAL_K, mode, n=3, steps=6, **VARIED)
    assert (resets >= 3).all()


@pytest.mark.parametrize("autoreset", [AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP])
@pytest.mark.parametrize("mode", ["delta_k", "steer"])
def test_other_action_modes_match_single_envs(mode, autoreset):
    # Under random actions these episodes outlast 200 steps; the time limit makes every lane
    # end and reset several times, so the lanes are compared across resets too.
    resets, ends = compare_with_sync(
        PARKING, autoreset, n=3, steps=200, max_episode_steps=60, action_mode=mode, **VARIED
    )
    assert (resets >= 3).all(), resets
    assert ends["truncated"] > 0, ends


def rollout(env, actions, seed):
    """Observations and rewards of every step (steps × lanes × 27) under ``actions``."""
    obs, _ = env.reset(seed=seed)
    rows = [np.column_stack([obs, np.zeros(env.num_envs)])]
    for a in actions:
        obs, rewards, *_ = env.step(a)
        rows.append(np.column_stack([obs, rewards]))
    return np.stack(rows)


def test_lanes_do_not_depend_on_the_batch_size():
    # 70 lanes are stepped on rayon's pool (from 64 lanes), fewer on the calling thread.
    n, steps = 70, 120
    space = gym.make(PARKING, action_mode="delta_k").action_space
    rng = np.random.default_rng(2)
    actions = rng.uniform(space.low, space.high, size=(steps, n, 3)).astype(np.float32)
    many = rollout(native(n=n, action_mode="delta_k", **VARIED), actions, seed=7)
    pair = native(n=2, action_mode="delta_k", **VARIED)
    for lanes in ([0, 1], [68, 69]):
        got = rollout(pair, actions[:, lanes], seed=[7 + i for i in lanes])
        assert np.array_equal(got, many[:, lanes])
    one = native(n=1, action_mode="delta_k", **VARIED)
    for lane in (5, 33, 64):
        assert np.array_equal(rollout(one, actions[:, [lane]], seed=7 + lane), many[:, [lane]])


def test_lanes_do_not_depend_on_the_thread_count():
    code = (
        "import gymnasium as gym, numpy as np, adapark, hashlib\n"
        "env = gym.make_vec('adapark/Parking-v0', num_envs=96, scenario='random',"
        " vehicle=['city', 'golf', 'camry'])\n"
        "obs, _ = env.reset(seed=5)\n"
        "a = np.full((96, 3), 0.004, np.float32)\n"
        "h = hashlib.sha256(obs.tobytes())\n"
        "for _ in range(60):\n"
        "    o, r, te, tr, _ = env.step(a)\n"
        "    h.update(o.tobytes()); h.update(r.tobytes()); h.update(te.tobytes())\n"
        "print(h.hexdigest())\n"
    )
    digests = set()
    for threads in ("1", "2"):
        out = subprocess.run(
            [sys.executable, "-c", code],
            env={**os.environ, "RAYON_NUM_THREADS": threads},
            capture_output=True,
            text=True,
            check=True,
        )
        digests.add(out.stdout.strip())
    assert len(digests) == 1


def test_seed_forms():
    env = native(n=3, **VARIED)
    by_int, _ = env.reset(seed=10)
    by_list, _ = env.reset(seed=[10, 11, 12])
    assert np.array_equal(by_int, by_list)
    single = gym.make(PARKING, **VARIED)
    assert np.array_equal(single.reset(seed=12)[0], by_int[2])
    with pytest.raises(adapark.InvalidConfigError, match="one per lane"):
        env.reset(seed=[1, 2])


def test_reset_mask_and_vehicle_option():
    env = native(n=4)
    env.reset(seed=0)
    for _ in range(5):
        env.step(np.zeros((4, 3), np.float32))
    mask = np.array([False, True, False, True])
    _, infos = env.reset(seed=0, options={"reset_mask": mask, "vehicle": "van"})
    assert np.array_equal(infos["_episode_seed"], mask)
    assert env.native.lane_info(1)["vehicle"]["name"] == "van"
    assert env.native.lane_info(0)["steps"] == 5 and env.native.lane_info(1)["steps"] == 0
    with pytest.raises(adapark.InvalidConfigError, match="reset_mask"):
        env.reset(options={"reset_mask": np.zeros(4, np.bool_)})


def test_disabled_autoreset_needs_a_masked_reset():
    env = native(n=2, autoreset_mode=AutoresetMode.DISABLED, action_mode="steer")
    env.reset(seed=0)
    drive = np.array([[0.0, 1.0], [0.0, 1.0]], np.float32)
    done = np.zeros(2, np.bool_)
    while not done.any():
        _, _, terminated, truncated, _ = env.step(drive)
        done = terminated | truncated
    with pytest.raises(adapark.CallOrderError, match="reset_mask"):
        env.step(drive)
    env.reset(options={"reset_mask": done})
    env.step(drive)


def test_errors():
    env = native(n=2)
    with pytest.raises(adapark.CallOrderError):
        env.step(np.zeros((2, 3), np.float32))
    env.reset(seed=0)
    with pytest.raises(adapark.InvalidActionError):
        env.step(np.zeros((3, 3), np.float32))
    bad = np.zeros((2, 3), np.float32)
    bad[1, 2] = np.nan
    with pytest.raises(adapark.InvalidActionError):
        env.step(bad)
    env.step(np.zeros((2, 3), np.float32))
    with pytest.raises(adapark.InvalidConfigError):
        native(n=2, autoreset_mode="sometimes")
    with pytest.raises(adapark.InvalidConfigError):
        native(n=2, render_mode="human")


def test_render_returns_every_lane():
    env = native(n=3, render_mode="rgb_array", frame_size=(64, 48))
    env.reset(seed=0)
    env.step(np.zeros((3, 3), np.float32))
    frames = env.render()
    assert len(frames) == 3 and all(f.shape == (48, 64, 3) for f in frames)
    with pytest.warns(UserWarning, match="render_mode"):
        assert native(n=1).render() is None


def test_planner_and_vehicle_can_be_changed():
    env = native(n=2, vehicle="i20")
    env.reset(seed=0)
    env.set_vehicle("van", lanes=[1])
    assert env.lane_vehicle(0) == "i20" and env.lane_vehicle(1) == "van"
    env.set_planner("static")
    assert env.planner == "static"
    obs, _ = env.reset(seed=0)
    assert obs[1, 23] > obs[0, 23]  # the van is longer
    obs, *_ = env.step(np.full((2, 3), 0.009, np.float32))
    assert np.allclose(obs[:, 15:18], 1.0), "static keeps Ki = 1"


def test_iterate_actions_like_gymnasium():
    env = native(n=3)
    actions = env.action_space.sample()
    rows = list(iterate(env.action_space, actions))
    assert len(rows) == 3 and data_equivalence(rows[0], actions[0])


def test_native_actions_of_any_memory_layout_step_alike():
    """C-ordered, Fortran-ordered and strided action arrays are read (and clipped) alike, and a
    bad entry is named by its lane and column in each."""
    rng = np.random.default_rng(3)
    rows = rng.uniform(-0.01, 0.03, size=(5, 3)).astype(np.float32)  # some outside [0, 0.02]
    layouts = {
        "c": np.ascontiguousarray(rows),
        "fortran": np.asfortranarray(rows),
        "strided": np.repeat(rows, 2, axis=1)[:, ::2],
    }
    results = {}
    for name, actions in layouts.items():
        batch = adapark.NativeBatch(
            5, action_mode="eta", action_low=[0.0] * 3, action_high=[0.02] * 3
        )
        batch.reset([10, 11, 12, 13, 14])
        for _ in range(3):
            obs, rewards, _, _ = batch.step(actions)
        results[name] = (obs.copy(), rewards.copy())
        bad = actions.copy(order="K")
        bad[3, 2] = np.inf
        with pytest.raises(adapark.InvalidActionError, match=r"action \[3, 2\] is inf"):
            batch.step(bad)
    for name in ("fortran", "strided"):
        np.testing.assert_array_equal(results[name][0], results["c"][0])
        np.testing.assert_array_equal(results[name][1], results["c"][1])


def test_reset_lanes_episode_seeds_and_ended_metrics():
    """The interface adapark.sb3 builds on: per-lane seeds and vehicles at a reset, the
    episodes' core seeds, and the metrics of the lanes that ended at the last step."""
    env = native(n=3, autoreset_mode=AutoresetMode.SAME_STEP, vehicle="i20")
    obs = env.reset_lanes([5, 6, 7], vehicles=[None, "van", None])
    seeds = env.episode_seeds
    assert seeds.dtype == np.uint64
    assert env.native.lane_info(1)["vehicle"]["name"] == "van"
    assert env.lane_vehicle(1) == "i20", "the vehicle applies to this episode only"
    # The same episodes as reset(seed=[5, 6, 7]), but for lane 1's vehicle.
    ref, infos = env.reset(seed=[5, 6, 7])
    assert np.array_equal(infos["episode_seed"], seeds)
    assert np.array_equal(obs[[0, 2]], ref[[0, 2]]) and obs[1, 23] > ref[1, 23]
    # None keeps a lane's generator: its next episode is a new one.
    env.reset_lanes([5, None, 7])
    after = env.episode_seeds
    assert after[0] == seeds[0] and after[2] == seeds[2] and after[1] != seeds[1]
    assert env.ended_metrics == {}
    with pytest.raises(adapark.InvalidConfigError, match="one seed"):
        env.reset_lanes([1, 2])
    short = native(n=2, autoreset_mode=AutoresetMode.SAME_STEP, config={"max_ticks": 5})
    short.reset_lanes([0, 1])
    for _ in range(5):
        _, _, terminated, truncated, infos = short.step(np.zeros((2, 3), np.float32))
    assert (terminated | truncated).all()
    ended = short.ended_metrics
    assert sorted(ended) == [0, 1]
    assert [ended[i]["steps"] for i in (0, 1)] == infos["final_info"]["metrics"]["steps"].tolist()
