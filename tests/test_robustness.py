"""The bad-input catalogue of docs/robustness.md, call order and determinism.

Every row of the catalogue's table names its test here (or in test_errors.py; the threads rows
in test_robustness_threads.py). Each bad input must raise a clear exception of the adapark tree,
never a panic, a hang, a crash or a NaN.
"""

from __future__ import annotations

import json
import os
import pickle
import subprocess
import sys

import adapark
import gymnasium as gym
import numpy as np
import pytest
from adapark import (
    CallOrderError,
    InvalidActionError,
    InvalidConfigError,
    InvalidScenarioError,
    InvalidVehicleError,
)

PARKING = "adapark/Parking-v0"
INITIAL_K = "adapark/InitialK-v0"


def make(**kwargs):
    return gym.make(PARKING, **kwargs)


def started(**kwargs):
    env = make(**kwargs)
    env.reset(seed=0)
    return env


def scenario(**changes):
    """The embedded ``empty`` scenario as a dict, with ``changes`` applied by dotted keys."""
    data = json.loads(adapark.scenario_json("empty"))
    for key, value in changes.items():
        *path, last = key.split("__")
        node = data
        for p in path:
            node = node[p]
        node[last] = value
    return data


# -- actions ---------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("action", "match"),
    [
        (np.array([0.001, np.nan, 0.001]), r"action\[1\] is nan"),
        (np.array([np.inf, 0.0, 0.0]), r"action\[0\] is inf"),
        (np.array([0.0, 0.0, -np.inf]), r"action\[2\] is -inf"),
    ],
)
def test_non_finite_action_names_the_entry(action, match):
    env = started()
    with pytest.raises(InvalidActionError, match=match):
        env.step(action)
    obs, *_ = env.step(np.zeros(3, np.float32))
    assert np.isfinite(obs).all()


@pytest.mark.parametrize(
    "action",
    [
        np.zeros(3, np.complex128),
        np.array(["1", "2", "3"]),
        np.zeros(3, np.bool_),
        np.array([0.0, None, 0.0], dtype=object),
        [0.0, "x", 0.0],
        {"eta": 0.001},
        object(),
    ],
    ids=["complex", "str", "bool", "object", "mixed-list", "dict", "object()"],
)
def test_wrong_dtype_action_is_rejected(action):
    env = started()
    with pytest.raises(InvalidActionError, match=r"real numbers|not an array"):
        env.step(action)


@pytest.mark.parametrize("action", [np.zeros(2), np.zeros((1, 3)), np.float32(0.0), np.zeros(0)])
def test_wrong_shape_action_is_rejected(action):
    env = started()
    with pytest.raises(InvalidActionError, match=r"shape \(3,\)"):
        env.step(action)


def test_integer_and_float64_actions_are_accepted():
    a, b = started(action_mode="delta_k"), started(action_mode="delta_k")
    oa = a.step(np.array([0, 0, 0], dtype=np.int64))[0]
    ob = b.step(np.zeros(3, dtype=np.float32))[0]
    assert np.array_equal(oa, ob)


@pytest.mark.parametrize("mode", ["eta", "delta_k", "steer"])
def test_out_of_range_actions_are_clipped_to_the_bounds(mode):
    a, b = started(action_mode=mode), started(action_mode=mode)
    space = a.action_space
    huge = np.where(np.arange(space.shape[0]) % 2 == 0, 1e40, -1e40)
    bound = np.where(huge > 0, space.high, space.low).astype(np.float32)
    ra, rb = a.step(huge), b.step(bound)
    assert np.array_equal(ra[0], rb[0]) and ra[1] == rb[1]
    assert np.isfinite(ra[0]).all()


def test_vector_env_actions_name_lane_and_entry():
    env = gym.make_vec(PARKING, num_envs=3)
    env.reset(seed=0)
    bad = np.zeros((3, 3), np.float32)
    bad[2, 1] = np.nan
    with pytest.raises(InvalidActionError, match=r"actions\[2, 1\] is nan"):
        env.step(bad)
    with pytest.raises(InvalidActionError, match="real numbers"):
        env.step(np.zeros((3, 3), np.complex64))
    with pytest.raises(InvalidActionError, match=r"shape \(3, 3\)"):
        env.step(np.zeros((3, 2)))
    obs, *_ = env.step(np.full((3, 3), 1e30))  # clipped
    assert np.isfinite(obs).all()


def test_initial_k_actions():
    env = gym.make(INITIAL_K, scenario="empty")
    env.reset(seed=0)
    with pytest.raises(InvalidActionError, match=r"action\[3\] is nan"):
        env.step(np.array([1, 1, 1, np.nan, 0, 0]))
    obs, *_ = env.step(np.array([1e9, -1e9, 1.0, 1e9, 0.0, -1.0]))  # clipped
    assert np.isfinite(obs).all()


# -- vehicles --------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("vehicle", "match"),
    [
        ((float("nan"), 1.8), "length_m"),
        ((4.0, float("inf")), "width_m"),
        ((0.0, 1.8), "length_m"),
        ((-4.0, 1.8), "length_m"),
        ((4.0, -1.0), "width_m"),
        ((50.0, 2.0), "length_m"),
        ((1e308, 2.0), "length_m"),
        ((4.0, 9.0), "width_m"),
        ((0.5, 2.0), "width_m"),
        ((1.0, 1.5), "width_m"),
    ],
    ids=[
        "nan-length",
        "inf-width",
        "zero-length",
        "negative-length",
        "negative-width",
        "50m-long",
        "1e308-long",
        "9m-wide",
        "wider-than-long",
        "wider-than-long-2",
    ],
)
def test_impossible_vehicle_dimensions(vehicle, match):
    with pytest.raises(InvalidVehicleError, match=match):
        make(vehicle=vehicle)


def test_vehicle_spec_with_wheelbase_longer_than_the_body():
    spec = adapark._adapark.vehicle_spec("i20")
    spec["wheelbase_m"] = spec["length_m"] + 0.5
    with pytest.raises(InvalidVehicleError, match=r"wheelbase_m .* not shorter"):
        adapark.NativeBatch(1, vehicle=json.dumps(spec))
    spec = adapark._adapark.vehicle_spec("i20")
    spec["max_steer_rad"] = 3.0
    with pytest.raises(InvalidVehicleError, match="max_steer_rad"):
        adapark.NativeBatch(1, vehicle=json.dumps(spec))
    with pytest.raises(InvalidVehicleError, match="number out of range"):
        adapark.NativeBatch(1, vehicle=json.dumps(spec).replace("3.0", "1e999"))


@pytest.mark.parametrize("vehicle", [None, 5, True, [], [1, 2, 3], (True, False), "{"])
def test_not_a_vehicle(vehicle):
    with pytest.raises(InvalidVehicleError):
        make(vehicle=vehicle)


def test_a_vehicle_too_big_for_the_scenario_is_a_scenario_error():
    with pytest.raises(InvalidScenarioError, match="start pose overlaps") as e:
        make(vehicle=(20.0, 4.0))
    assert 'vehicle (20.0, 4.0) does not fit scenario "paper-static"' in str(e.value)


BIG = (20.0, 4.0)
TOO_BIG = r'vehicle \(20.0, 4.0\) does not fit scenario "paper-static": the start pose overlaps'


def test_a_vehicle_list_with_a_car_too_big_fails_at_construction():
    # Not at the reset that happens to draw the big car: every vehicle of the list is checked.
    with pytest.raises(InvalidScenarioError, match=TOO_BIG):
        make(vehicle=["city", BIG])
    with pytest.raises(InvalidScenarioError, match=TOO_BIG):
        gym.make_vec(PARKING, num_envs=3, vehicle=["city", "golf", BIG])
    with pytest.raises(InvalidScenarioError, match=r"vehicle \(20.0, 4.0\) does not fit the gen"):
        make(vehicle=[BIG, "city"], scenario="random")
    with pytest.raises(InvalidScenarioError, match=TOO_BIG):
        gym.make(INITIAL_K, vehicle=["i20", BIG])
    # Every preset fits every embedded scenario, so "random" builds.
    for name in adapark.scenario_names():
        make(vehicle="random", scenario=name).reset(seed=0)


def test_a_car_too_big_given_later_is_refused_and_changes_nothing():
    env = started(vehicle="random")
    with pytest.raises(InvalidScenarioError, match=TOO_BIG):
        env.reset(seed=1, options={"vehicle": ["city", BIG]})
    assert np.isfinite(env.step(np.zeros(3, np.float32))[0]).all()
    # The generator was not reseeded by the refused reset.
    reference = started(vehicle="random")
    assert np.array_equal(env.reset()[0], reference.reset()[0])
    vec = gym.make_vec(PARKING, num_envs=2)
    vec.reset(seed=0)
    with pytest.raises(InvalidScenarioError, match=TOO_BIG):
        vec.unwrapped.set_vehicle(["golf", BIG])
    assert vec.unwrapped.lane_vehicle(0) == "i20"
    vec.unwrapped.set_planner("static")
    with pytest.raises(InvalidScenarioError, match=TOO_BIG):
        vec.reset(seed=0, options={"vehicle": BIG})
    # Nothing was rebuilt: the lanes step on, and the new planner waits for the next reset.
    vec.step(np.zeros((2, 3), np.float32))
    assert vec.unwrapped.planner == "static" and vec.unwrapped._pending_spec is not None
    batch = adapark.NativeBatch(2)
    with pytest.raises(InvalidScenarioError, match=TOO_BIG):
        batch.check_vehicles(["i20", BIG])
    with pytest.raises(InvalidVehicleError, match=r"vehicle \(0.5, 2.0\): .*width_m"):
        batch.check_vehicles([(0.5, 2.0)])


def test_sb3_vec_env_checks_every_vehicle_up_front():
    pytest.importorskip("stable_baselines3")
    from adapark.sb3 import ParkingVecEnv

    with pytest.raises(InvalidScenarioError, match=TOO_BIG):
        ParkingVecEnv(2, vehicle=["city", BIG])
    env = ParkingVecEnv(2)
    env.reset()
    with pytest.raises(InvalidScenarioError, match=TOO_BIG):
        env.set_attr("vehicle", BIG, indices=[1])
    assert env.get_attr("vehicle") == ["i20", "i20"]
    env.set_options([{}, {"vehicle": ["city", BIG]}])
    with pytest.raises(InvalidScenarioError, match=TOO_BIG):
        env.reset()


def test_impossible_vehicle_in_reset_options_leaves_the_env_usable():
    env = started()
    with pytest.raises(InvalidVehicleError):
        env.reset(seed=1, options={"vehicle": (0.5, 2.0)})
    obs, *_ = env.step(np.zeros(3, np.float32))
    assert np.isfinite(obs).all()


# -- scenario files --------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ('{"version": 1, "name": ', "line 1"),
        ("", "EOF"),
        ("null", "expected struct Scenario"),
        ('"x"', "expected struct Scenario"),
        ("1e999999", "number out of range"),
        ("[" * 200_000, "not a valid scenario"),
        ('{"a":' * 200_000, "not a valid scenario"),
        ("[" + "1," * 2_000_000 + "1]", "not a valid scenario"),
    ],
    ids=["truncated", "empty", "null", "string", "huge-number", "deep-array", "deep-object", "2M"],
)
def test_malformed_scenario_files(tmp_path, text, match):
    path = tmp_path / "bad.json"
    path.write_text(text)
    with pytest.raises(InvalidScenarioError, match=match) as e:
        make(scenario=str(path))
    assert "bad.json" in str(e.value)


def test_truncated_embedded_scenario(tmp_path):
    text = adapark.scenario_json("paper-static")
    path = tmp_path / "cut.json"
    for end in (1, len(text) // 3, len(text) - 2):
        path.write_text(text[:end])
        with pytest.raises(InvalidScenarioError, match=r"cut.json: not a valid scenario"):
            make(scenario=str(path))


def test_non_utf8_scenario_file(tmp_path):
    path = tmp_path / "latin1.json"
    path.write_bytes(b'{"version": 1, "name": "caf\xe9"}')
    with pytest.raises(InvalidScenarioError, match="UTF-8"):
        make(scenario=str(path))


def test_oversized_scenario_file_is_not_read(tmp_path):
    path = tmp_path / "huge.json"
    with open(path, "wb") as f:
        f.truncate(16 * 1024 * 1024 + 1)
    with pytest.raises(InvalidScenarioError, match="16 MiB"):
        make(scenario=str(path))


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="needs /dev/zero")
def test_device_as_scenario_file_does_not_hang():
    with pytest.raises(InvalidScenarioError, match="not a regular file"):
        make(scenario="/dev/zero")


def test_directory_as_scenario_file(tmp_path):
    with pytest.raises(InvalidScenarioError, match="not a regular file"):
        make(scenario=str(tmp_path))


@pytest.mark.parametrize(
    ("changes", "match"),
    [
        ({"version": 2}, "version` is 2"),
        ({"version": 0}, "version` is 0"),
        ({"version": -1}, "expected u32"),
        ({"version": "1"}, "expected u32"),
        ({"version": 10**30}, "expected u32"),
    ],
    ids=["2", "0", "negative", "string", "10^30"],
)
def test_wrong_version(changes, match):
    with pytest.raises(InvalidScenarioError, match=match):
        make(scenario=scenario(**changes))


@pytest.mark.parametrize(
    ("changes", "match"),
    [
        ({"world__width_m": 1e308}, "world.width_m"),
        ({"world__height_m": 1e6}, "world.height_m"),
        ({"lane_y_m": -1e300}, "lane_y_m"),
        ({"start__x_m": 1e300}, "start"),
        ({"start__heading_rad": 1e300}, None),
        ({"slot__x_max_m": 1e9}, "slot"),
    ],
    ids=["width-1e308", "height-1e6", "lane", "start", "heading-1e300", "slot"],
)
def test_hostile_numbers(changes, match):
    if match is None:  # a finite angle, however large, is a valid heading
        env = make(scenario=scenario(**changes))
        obs, _ = env.reset(seed=0)
        assert np.isfinite(obs).all()
        return
    with pytest.raises(InvalidScenarioError, match=match):
        make(scenario=scenario(**changes))


def test_hostile_arrays():
    wall = {"from": [1.0, 1.0], "to": [2.0, 1.0]}
    with pytest.raises(InvalidScenarioError, match=r"walls.*at most 256"):
        make(scenario=scenario(walls=[wall] * 100_000))
    circle = {"shape": {"kind": "circle", "center": [10.0, 9.0], "radius": 0.3}}
    with pytest.raises(InvalidScenarioError, match=r"obstacles.*at most 256"):
        make(scenario=scenario(obstacles=[circle] * 300))
    polygon = {"shape": {"kind": "polygon", "points": [[1.0, 1.0]] * 100_000}}
    with pytest.raises(InvalidScenarioError, match="3 to 64 vertices"):
        make(scenario=scenario(obstacles=[polygon]))
    moving = {
        **circle,
        "motion": {"waypoints": [[10.0, 9.0]] * 10_000, "speed_m_s": 1.0},
    }
    with pytest.raises(InvalidScenarioError, match="1 to 256 waypoints"):
        make(scenario=scenario(obstacles=[moving]))


def test_goal_outside_the_world():
    with pytest.raises(InvalidScenarioError, match="slot"):
        make(scenario=scenario(slot__x_min_m=25.0, slot__x_max_m=30.0))
    # With the kerb on the world's edge the slot's start used to go unchecked.
    with pytest.raises(InvalidScenarioError, match="slot"):
        make(scenario=scenario(slot__kerb_y_m=0.0, slot__depth_m=2.0, slot__x_min_m=-1e300))


def test_start_inside_an_obstacle():
    data = scenario()
    start = data["start"]
    rock = {"kind": "box", "center": [start["x_m"] + 1.0, start["y_m"]], "size": [0.5, 0.5]}
    data["obstacles"] = [{"name": "rock", "shape": rock}]
    with pytest.raises(InvalidScenarioError, match=r"overlaps obstacles\[0\] \(rock\)"):
        make(scenario=data)


def test_scenario_of_the_wrong_type():
    for bad in (5, None, ["empty"], b"empty"):
        with pytest.raises(InvalidScenarioError):
            make(scenario=bad)


# -- num_envs --------------------------------------------------------------------------------


@pytest.mark.parametrize("n", [0, -1, 1.5, "3", None, 10**7, 2**70])
def test_bad_num_envs(n):
    with pytest.raises(InvalidConfigError, match="num_envs"):
        gym.make_vec(PARKING, num_envs=n)


def test_num_envs_too_large_for_memory_fails_before_allocating():
    # Recording the trace needs a row per tick: 10^6 lanes × 2400 ticks is far beyond any
    # machine, and the error comes before anything is allocated.
    with pytest.raises(InvalidConfigError, match="MiB available; use fewer lanes"):
        gym.make_vec(PARKING, num_envs=1_000_000, render_mode="rgb_array")
    config = json.dumps({"max_ticks": 10_000_000, "record_trace": True})
    with pytest.raises(InvalidConfigError, match="with the recorded trace"):
        adapark.NativeBatch(1000, config_json=config)


@pytest.mark.parametrize("n", [0, 1_000_001, -1, 2**70, 1.5, True, "3", None])
def test_native_batch_lane_counts(n):
    # A negative or huge count was Python's bare OverflowError (the argument is unsigned).
    with pytest.raises(InvalidConfigError, match=r"num_lanes must be an int in \[1, 1000000\]"):
        adapark.NativeBatch(n)


def _native_int_calls():
    """(call, name the error must give) for every integer argument of the native API."""
    batch = adapark.NativeBatch(3, scenario="empty")
    batch.reset([0, 1, 2])
    zeros = np.zeros((3, 3), np.float32)
    restart = np.array([True, False, False])
    native = adapark._adapark
    calls = [
        (lambda: adapark.NativeBatch(2, ticks_per_step=-1), r"ticks_per_step must be an int in"),
        (lambda: adapark.NativeBatch(2, ticks_per_step=2**64), "ticks_per_step"),
        (lambda: batch.reset([0, 1, -2]), r"seeds\[2\] must be an int >= 0 and below 2\*\*64"),
        (lambda: batch.reset([0, 2**64, 2]), r"seeds\[1\]"),
        (lambda: batch.reset([0, 1, 1.5]), r"seeds\[2\]"),
        (lambda: batch.reset("abc"), "seeds must be a list of ints"),
        (lambda: batch.reset([0], lanes=[-1]), r"lanes\[0\]"),
        (lambda: batch.step(zeros, restart=restart, seeds=[-1]), r"seeds\[0\]"),
        (lambda: batch.metrics(-1), "lane must be an int >= 0"),
        (lambda: batch.lane_info(2**70), "lane must be"),
        (lambda: batch.trace(-1), "lane must be"),
        (lambda: batch.scenario_json(-1), "lane must be"),
        (lambda: batch.render_rgb(-1), "lane must be"),
        (lambda: batch.render_rgb(0, -3, 100), "width must be"),
        (lambda: batch.render_rgb(0, 100, -3), "height must be"),
        (lambda: adapark.simulate(seed=-1), "seed must be"),
        (lambda: adapark.simulate(seed=2**64), "seed must be"),
        (lambda: adapark.simulate(frame_size=(-1, 100)), r"frame_size\[0\]"),
        (lambda: adapark.simulate(frame_size=(100, 100, 3)), r"frame_size must be \(width"),
        (lambda: native.generate_scenario("{}", -5), "seed must be"),
    ]
    return batch, calls


def test_negative_and_huge_ints_of_the_native_api_name_the_argument():
    batch, calls = _native_int_calls()
    before = batch.observations.copy()
    for call, match in calls:
        with pytest.raises(InvalidConfigError, match=match):
            call()
    # The refused calls changed nothing.
    assert np.array_equal(batch.observations, before)
    # Numpy integers and large seeds in range are accepted.
    batch.reset(np.array([0, 2**63, 2**64 - 1], dtype=np.uint64))
    batch.reset([np.int64(5)], lanes=[np.int64(1)])
    assert batch.lane_info(np.int32(1))["seed"] == 5


# -- call order ------------------------------------------------------------------------------


def test_step_before_reset_everywhere():
    with pytest.raises(CallOrderError, match="reset"):
        adapark.ParkingEnv().step(np.zeros(3, np.float32))
    # Through gymnasium.make, Gymnasium's OrderEnforcing wrapper says it first.
    with pytest.raises(gym.error.ResetNeeded):
        make().step(np.zeros(3, np.float32))
    env = gym.make_vec(PARKING, num_envs=2)
    with pytest.raises(CallOrderError, match="reset"):
        env.step(np.zeros((2, 3), np.float32))
    with pytest.raises(CallOrderError, match="reset"):
        adapark.NativeBatch(2).step(np.zeros((2, 3), np.float32))


@pytest.mark.parametrize("env_id", [PARKING, INITIAL_K])
def test_calls_after_close_are_call_order_errors(env_id):
    env = gym.make(env_id, render_mode="rgb_array")
    env.reset(seed=0)
    env.close()
    env.close()  # closing twice is fine
    a = env.action_space.sample()
    with pytest.raises(CallOrderError, match="closed"):
        env.step(a)
    with pytest.raises(CallOrderError, match="closed"):
        env.reset(seed=0)
    with pytest.raises(CallOrderError, match="closed"):
        env.render()


def test_vector_env_after_close():
    env = gym.make_vec(PARKING, num_envs=3)
    env.reset(seed=0)
    env.close()
    with pytest.raises(CallOrderError, match="closed"):
        env.step(np.zeros((3, 3), np.float32))
    with pytest.raises(CallOrderError, match="closed"):
        env.reset(seed=0)
    assert env.native.closed


def test_sb3_vec_env_after_close():
    pytest.importorskip("stable_baselines3")
    from adapark.sb3 import ParkingVecEnv

    env = ParkingVecEnv(2)
    env.reset()
    env.close()
    with pytest.raises(CallOrderError, match="closed"):
        env.step(np.zeros((2, 3), np.float32))
    with pytest.raises(CallOrderError, match="closed"):
        env.reset()


def test_vector_lane_stepped_after_its_end_without_autoreset():
    env = gym.make_vec(PARKING, num_envs=2, action_mode="steer", autoreset_mode="Disabled")
    env.reset(seed=0)
    done = np.zeros(2, bool)
    for _ in range(2000):
        *_, te, tr, _ = env.step(np.tile([0.0, 1.0], (2, 1)).astype(np.float32))
        done = te | tr
        if done.any():
            break
    assert done.any()
    with pytest.raises(CallOrderError, match="reset them"):
        env.step(np.zeros((2, 2), np.float32))


# -- determinism -----------------------------------------------------------------------------


def _finish(env, actions):
    """Steps until the episode ends or the actions run out; returns every step's results."""
    rows = []
    for a in actions:
        obs, reward, term, trunc, info = env.step(a)
        rows.append((obs.tobytes(), reward, term, trunc, info["outcome"]))
        if term or trunc:
            break
    return rows


@pytest.mark.parametrize("mode", ["eta", "delta_k", "steer"])
def test_pickle_mid_episode_continues_identically_to_the_end(mode):
    env = gym.make(
        PARKING, action_mode=mode, vehicle="random", scenario="random", sensor_noise=0.03
    )
    env.reset(seed=11)
    rng = np.random.default_rng(0)
    space = env.action_space
    head = rng.uniform(space.low, space.high, size=(10, space.shape[0])).astype(np.float32)
    if mode == "steer":
        head[:, 1] = 0.3
    for a in head:
        env.step(a)
    twin = pickle.loads(pickle.dumps(env))
    tail = rng.uniform(space.low, space.high, size=(3000, space.shape[0])).astype(np.float32)
    if mode == "steer":
        tail[:, 1] = np.abs(tail[:, 1])
    assert _finish(twin, tail) == _finish(env, tail)
    # ... and the next episodes, drawn from the pickled generator, too.
    assert np.array_equal(env.reset()[0], twin.reset()[0])


def test_pickle_of_a_vector_env_mid_episode_continues_identically():
    n = 8
    env = gym.make_vec(
        PARKING, num_envs=n, action_mode="delta_k", scenario="random", vehicle="random"
    )
    env.reset(seed=3)
    rng = np.random.default_rng(1)
    actions = rng.uniform(-0.05, 0.05, size=(400, n, 3)).astype(np.float32)
    for a in actions[:40]:
        env.step(a)
    twin = pickle.loads(pickle.dumps(env))
    for a in actions[40:]:
        ra, rb = env.step(a), twin.step(a)
        assert np.array_equal(ra[0], rb[0])
        assert np.array_equal(ra[1], rb[1])
        assert np.array_equal(ra[2], rb[2]) and np.array_equal(ra[3], rb[3])


def test_native_batch_pickle_after_restarts_continues_identically():
    n = 4
    batch = adapark.NativeBatch(n, scenario="paper-static", action_mode="eta")
    batch.reset([1, 2, 3, 4])
    rng = np.random.default_rng(5)
    for t in range(60):
        restart = np.zeros(n, bool)
        restart[t % n] = t % 7 == 0
        seeds = [1000 + t] if restart.any() else None
        batch.step(rng.uniform(0, 0.01, (n, 3)).astype(np.float32), restart=restart, seeds=seeds)
    twin = pickle.loads(pickle.dumps(batch))
    for _ in range(200):
        a = rng.uniform(0, 0.01, (n, 3)).astype(np.float32)
        ended = batch.terminated | batch.truncated
        if ended.any():
            break
        ra, rb = batch.step(a), twin.step(a)
        assert np.array_equal(ra[0], rb[0]) and np.array_equal(ra[1], rb[1])
    assert batch.outcomes() == twin.outcomes()


_THREADS_CODE = """
import gymnasium as gym, numpy as np, adapark, hashlib
h = hashlib.sha256()
vec = gym.make_vec('adapark/InitialK-v0', num_envs=80, scenario='random', vehicle='random',
                   autoreset_mode='SameStep')
obs, _ = vec.reset(seed=9)
h.update(obs.tobytes())
a = np.tile(np.array([1.0, 1.2, 0.8, 0.002, 0.002, 0.002], np.float32), (80, 1))
for _ in range(2):
    o, r, te, tr, _ = vec.step(a)
    h.update(o.tobytes() + r.tobytes() + te.tobytes())
vec = gym.make_vec('adapark/Parking-v0', num_envs=70, action_mode='steer', scenario='random')
obs, _ = vec.reset(seed=2)
rng = np.random.default_rng(0)
for _ in range(80):
    o, r, te, tr, _ = vec.step(rng.uniform(-1, 1, (70, 2)).astype(np.float32))
    h.update(o.tobytes() + r.tobytes() + te.tobytes() + tr.tobytes())
print(h.hexdigest())
"""


def test_initial_k_and_steer_lanes_do_not_depend_on_the_thread_count():
    digests = set()
    for threads in ("1", "2", "3"):
        out = subprocess.run(
            [sys.executable, "-c", _THREADS_CODE],
            env={**os.environ, "RAYON_NUM_THREADS": threads},
            capture_output=True,
            text=True,
            check=True,
        )
        digests.add(out.stdout.strip())
    assert len(digests) == 1


def test_vector_lane_equals_single_env_under_random_actions_and_resets():
    n, steps = 5, 300
    vec = gym.make_vec(
        PARKING, num_envs=n, action_mode="steer", scenario="random", vehicle="random"
    )
    rng = np.random.default_rng(8)
    actions = rng.uniform(-1, 1, size=(steps, n, 2)).astype(np.float32)
    vec.reset(seed=40)
    got = [vec.step(a)[0] for a in actions]
    for lane in (0, 3):
        single = gym.make(PARKING, action_mode="steer", scenario="random", vehicle="random")
        obs, _ = single.reset(seed=40 + lane)
        for t in range(steps):
            obs, _, term, trunc, _ = single.step(actions[t, lane])
            assert np.array_equal(got[t][lane], obs), (lane, t)
            if term or trunc:
                # NEXT_STEP autoreset: the lane's next step starts the next episode.
                obs, _ = single.reset()
                if t + 1 < steps:
                    assert np.array_equal(got[t + 1][lane], obs), (lane, t + 1)
                break
