"""Threads: one env, native batch, vector env or SB3 VecEnv used from two Python threads.

The "Call order and threads" rows of docs/robustness.md. A call that contends with another
thread's must raise a clear ``CallOrderError`` and change nothing, never a bare ``RuntimeError``
or a panic; two threads stepping two envs must run in parallel and give exactly the results of
sequential runs. The rest of the catalogue is tested in test_robustness.py.
"""

from __future__ import annotations

import hashlib
import json
import pickle
import threading
import time

import adapark
import gymnasium as gym
import numpy as np
import pytest
from adapark import CallOrderError

PARKING = "adapark/Parking-v0"


def _contend(call_a, call_b, delay_b=0.0):
    """Runs both calls at once (the second ``delay_b`` seconds later); returns what each
    returned or raised."""
    barrier = threading.Barrier(2)
    out: list = [None, None]

    def run(i, call):
        barrier.wait()
        if i == 1 and delay_b:
            time.sleep(delay_b)
        try:
            out[i] = ("ok", call())
        except Exception as e:
            out[i] = ("error", e)

    threads = [threading.Thread(target=run, args=(i, c)) for i, c in enumerate((call_a, call_b))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return out


def _long_step_env():
    # The car stands still: every step is 10000 ticks with identical results.
    env = adapark.ParkingEnv(
        action_mode="steer", scenario="empty", ticks_per_step=10_000, config={"max_ticks": 10**7}
    )
    env.reset(seed=0)
    return env


def test_one_env_from_two_threads_gets_a_clear_error():
    env = _long_step_env()
    still = np.zeros(2, np.float32)
    reference = _long_step_env().step(still)
    clashes = 0
    for _ in range(20):
        results = _contend(lambda: env.step(still), lambda: env.step(still))
        for kind, value in results:
            if kind == "error":
                assert isinstance(value, CallOrderError), repr(value)
                assert "another thread" in str(value)
                clashes += 1
            else:
                assert np.array_equal(value[0], reference[0]) and value[1] == reference[1]
        assert any(kind == "ok" for kind, _ in results)
        if clashes >= 3:
            break
    assert clashes > 0


def test_one_native_batch_from_two_threads_gets_a_clear_error():
    config = json.dumps({"max_ticks": 10**7})
    batch = adapark.NativeBatch(
        64, scenario="empty", action_mode="steer", ticks_per_step=2000, config_json=config
    )
    batch.reset(list(range(64)))
    still = np.zeros((64, 2), np.float32)
    clashes = 0
    for _ in range(20):
        results = _contend(lambda: batch.step(still), lambda: batch.reset(list(range(64))))
        for kind, value in results:
            if kind == "error":
                assert isinstance(value, CallOrderError), repr(value)
                assert "in use by another thread" in str(value)
                clashes += 1
        assert any(kind == "ok" for kind, _ in results)
        if clashes >= 3:
            break
    assert clashes > 0
    assert np.isfinite(batch.observations).all()
    # Reading it while another thread steps it is the same clear error (was pyo3's bare
    # `RuntimeError: Already mutably borrowed`).
    readers = [
        lambda: batch.observations,
        lambda: batch.num_lanes,
        lambda: batch.metrics(0),
        lambda: batch.lane_info(0),
        lambda: batch.outcomes(),
        lambda: pickle.dumps(batch),
    ]
    for read in readers:
        clashes = 0
        for _ in range(20):
            results = _contend(lambda: batch.step(still), read, delay_b=0.002)
            clashes += _clashes(results, [None, None])
            if clashes:
                break
        assert clashes > 0


# Lanes of the long-step vector envs: a standing car among bodies that do not move is not
# read again, so a tick costs little and the lanes make the step long (10 ms or more).
LANES = 16


def _long_step_vector_env(sb3=False):
    kwargs = {
        "action_mode": "steer",
        "scenario": "empty",
        "ticks_per_step": 10_000,
        "config": {"max_ticks": 10**7},
        "max_episode_steps": None,
    }
    if sb3:
        from adapark.sb3 import ParkingVecEnv

        env = ParkingVecEnv(LANES, **kwargs)
        env.seed(0)
        env.reset()
        return env
    env = gym.make_vec(PARKING, num_envs=LANES, **kwargs)
    env.reset(seed=0)
    return env


def _clashes(results, references):
    """Checks the results of two contending calls (a result equal to its reference, when it
    has one, or a clear error); returns how many were refused."""
    clashes = 0
    for (kind, value), reference in zip(results, references, strict=True):
        if kind == "error":
            assert isinstance(value, CallOrderError), repr(value)
            assert "in use by another thread" in str(value)
            clashes += 1
        elif reference is not None:
            assert np.array_equal(value[0], reference[0]) and np.array_equal(value[1], reference[1])
    assert any(kind == "ok" for kind, _ in results)
    return clashes


def _assert_each_clashes_with_a_step(env, still, reference, others):
    """Runs each of ``others`` (the first a second ``env.step(still)``, whose result is
    ``reference`` when it is not refused) while ``env.step(still)`` runs, up to 20 tries, and
    asserts that at least one call of each pair was refused cleanly."""
    for other in others:
        clashes = 0
        for _ in range(20):
            # The second call comes while the first (about 10 ms or more) is running.
            results = _contend(lambda: env.step(still), other, delay_b=0.002)
            clashes += _clashes(results, [reference, reference if other is others[0] else None])
            if clashes:
                break
        assert clashes > 0


def test_one_vector_env_from_two_threads_gets_a_clear_error():
    env = _long_step_vector_env()
    still = np.zeros((LANES, 2), np.float32)
    reference = _long_step_vector_env().step(still)
    others = [
        lambda: env.step(still),
        lambda: env.reset(seed=0),
        lambda: env.unwrapped.set_vehicle("city"),
        lambda: env.unwrapped.set_planner("static"),
    ]
    _assert_each_clashes_with_a_step(env, still, reference, others)
    # The refused calls changed nothing: the lanes' generators still give the episodes of a
    # vector env seeded the same way.
    env.unwrapped._pending_spec = None
    env.unwrapped.set_vehicle("i20")
    obs, _ = env.reset(seed=3)
    assert np.array_equal(obs, _long_step_vector_env().reset(seed=3)[0])


def test_one_sb3_vec_env_from_two_threads_gets_a_clear_error():
    pytest.importorskip("stable_baselines3")
    env = _long_step_vector_env(sb3=True)
    still = np.zeros((LANES, 2), np.float32)
    reference = _long_step_vector_env(sb3=True).step(still)
    others = [
        lambda: env.step(still),
        env.reset,
        lambda: env.set_attr("vehicle", "city"),
        lambda: env.env_method("lane_info"),
    ]
    _assert_each_clashes_with_a_step(env, still, reference, others)


def test_two_threads_step_two_sb3_vec_envs_correctly():
    pytest.importorskip("stable_baselines3")
    from adapark.sb3 import ParkingVecEnv

    n, steps = 70, 100
    actions = np.random.default_rng(5).uniform(0.0, 0.01, size=(2, steps, n, 3))

    def run(k):
        env = ParkingVecEnv(n, scenario="random", vehicle="random")
        env.seed(10 * k)
        env.reset()
        h = hashlib.sha256()
        for t in range(steps):
            obs, rewards, dones, _ = env.step(actions[k, t].astype(np.float32))
            h.update(obs.tobytes() + rewards.tobytes() + dones.tobytes())
        return h.hexdigest()

    sequential = [run(0), run(1)]
    parallel = _contend(lambda: run(0), lambda: run(1))
    assert [kind for kind, _ in parallel] == ["ok", "ok"]
    assert [digest for _, digest in parallel] == sequential


def test_two_threads_step_two_vector_envs_correctly():
    n, steps = 70, 150
    rng = np.random.default_rng(4)
    actions = rng.uniform(0.0, 0.01, size=(2, steps, n, 3)).astype(np.float32)
    kwargs = {"scenario": "random", "vehicle": ["city", "golf", "range-rover"]}

    def run(k):
        env = gym.make_vec(PARKING, num_envs=n, **kwargs)
        env.reset(seed=100 * k)
        h = hashlib.sha256()
        for t in range(steps):
            obs, rewards, te, tr, _ = env.step(actions[k, t])
            h.update(obs.tobytes() + rewards.tobytes() + te.tobytes() + tr.tobytes())
        return h.hexdigest()

    sequential = [run(0), run(1)]
    parallel = _contend(lambda: run(0), lambda: run(1))
    assert [kind for kind, _ in parallel] == ["ok", "ok"]
    assert [digest for _, digest in parallel] == sequential
