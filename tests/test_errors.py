"""Every user mistake gets a clear exception of the adapark tree."""

import json

import adapark
import gymnasium as gym
import numpy as np
import pytest
from adapark import (
    AdaparkError,
    CallOrderError,
    InvalidActionError,
    InvalidConfigError,
    InvalidScenarioError,
    InvalidVehicleError,
)


def test_tree():
    for cls in (InvalidVehicleError, InvalidScenarioError, InvalidActionError, InvalidConfigError):
        assert issubclass(cls, AdaparkError) and issubclass(cls, ValueError)
        assert cls.__module__ == "adapark"
    assert issubclass(CallOrderError, AdaparkError) and issubclass(CallOrderError, RuntimeError)
    assert not issubclass(CallOrderError, ValueError)


def make(**kwargs):
    return gym.make("adapark/Parking-v0", **kwargs)


@pytest.mark.parametrize(
    "action",
    [
        [np.nan, 0.0, 0.0],
        [0.0, np.inf, 0.0],
        [0.0, 0.0, -np.inf],
        [0.001, 0.001],
        [[0.001, 0.001, 0.001]],
        ["a", "b", "c"],
        None,
    ],
)
def test_bad_actions(action):
    env = make()
    env.reset(seed=0)
    with pytest.raises(InvalidActionError):
        env.step(action)
    # The env is still usable afterwards.
    env.step(np.zeros(3, np.float32))


def test_bad_native_actions_name_the_entry():
    batch = adapark.NativeBatch(2, action_mode="steer")
    batch.reset([0, 1])
    bad = np.zeros((2, 2), np.float32)
    bad[1, 0] = np.nan
    with pytest.raises(InvalidActionError, match=r"\[1, 0\]"):
        batch.step(bad)
    with pytest.raises(InvalidActionError, match=r"shape \(2, 2\)"):
        batch.step(np.zeros((3, 2), np.float32))


def test_step_before_reset():
    env = adapark.ParkingEnv()
    with pytest.raises(CallOrderError, match="reset"):
        env.step(np.zeros(3, np.float32))
    with pytest.raises(CallOrderError):
        adapark.NativeBatch(1).metrics(0)


def test_step_after_the_end():
    env = adapark.ParkingEnv(action_mode="steer", scenario="paper-static")
    env.reset(seed=0)
    terminated = truncated = False
    while not (terminated or truncated):
        _, _, terminated, truncated, _ = env.step(np.array([0.0, 1.0], np.float32))
    with pytest.raises(CallOrderError, match="already ended"):
        env.step(np.array([0.0, 1.0], np.float32))
    env.reset(seed=1)
    env.step(np.array([0.0, 1.0], np.float32))


def test_first_reset_must_cover_every_lane():
    batch = adapark.NativeBatch(2)
    with pytest.raises(CallOrderError):
        batch.reset([1], lanes=[0])
    with pytest.raises(InvalidConfigError, match="one seed per lane"):
        batch.reset([1])
    with pytest.raises(InvalidConfigError, match="distinct"):
        batch.reset([1, 2], lanes=[0, 0])


@pytest.mark.parametrize(
    "vehicle", ["bus-9000", (0.0, 1.8), (4.0, float("nan")), (50.0, 2.0), '{"length_m": 1}']
)
def test_bad_vehicles(vehicle):
    with pytest.raises(InvalidVehicleError):
        make(vehicle=vehicle)


def test_unknown_vehicle_lists_presets():
    with pytest.raises(InvalidVehicleError, match="range-rover"):
        make(vehicle="tank")


def test_unknown_scenario_lists_the_embedded_ones():
    with pytest.raises(InvalidScenarioError, match="paper-static"):
        make(scenario="no-such-scenario")


def test_bad_scenario_file_names_file_and_field(tmp_path):
    data = json.loads(adapark.scenario_json("empty"))
    data["slot"]["depth_m"] = 50.0
    path = tmp_path / "deep-slot.json"
    path.write_text(json.dumps(data))
    with pytest.raises(InvalidScenarioError) as e:
        make(scenario=str(path))
    assert "deep-slot.json" in str(e.value) and "slot" in str(e.value)
    path.write_text('{"version": 1,')
    with pytest.raises(InvalidScenarioError, match="line"):
        make(scenario=str(path))
    data = json.loads(adapark.scenario_json("empty"))
    data["bogus"] = 1
    with pytest.raises(InvalidScenarioError, match="bogus"):
        make(scenario=data)


def test_blocked_start_is_a_scenario_error():
    data = json.loads(adapark.scenario_json("empty"))
    start = data["start"]
    data["obstacles"] = [
        {"name": "boulder", "shape": {"kind": "circle", "center": [start["x_m"], start["y_m"]],
                                      "radius": 0.5}}
    ]  # fmt: skip
    with pytest.raises(InvalidScenarioError, match="boulder"):
        make(scenario=data)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"action_mode": "fly"},
        {"planner": "clever"},
        {"sensor_noise": float("nan")},
        {"sensor_noise": 9.0},
        {"ticks_per_step": 0},
        {"eta_max": -1.0},
        {"render_mode": "ascii"},
        {"config": {"dt_s": 0.0}},
        {"config": {"no_such_field": 1}},
    ],
)
def test_bad_settings(kwargs):
    with pytest.raises(InvalidConfigError):
        make(**kwargs)


@pytest.mark.parametrize(
    ("config", "field"),
    [
        ({"planner": {"parking": "plan"}}, "planner.parking"),
        # The controller removed in v0.2.0.
        ({"planner": {"parking": "reactive"}}, "planner.parking"),
        ({"planner": {"update_policy": "sometimes"}}, "planner.update_policy"),
        ({"sensors": {"max_range_m": "far"}}, "sensors.max_range_m"),
        ({"reward": {"success": [1]}}, "reward.success"),
    ],
)
def test_bad_config_values_name_the_field(config, field):
    with pytest.raises(InvalidConfigError, match=rf"episode configuration: {field}[: ]"):
        make(config=config)


def test_bad_generator_is_a_scenario_error():
    with pytest.raises(InvalidScenarioError, match="slot_length_m"):
        make(scenario={"slot_length_m": [9.0, 2.0]})
    with pytest.raises(InvalidConfigError, match="bogus"):
        make(scenario={"bogus": 1})


def test_tampered_pickle_state_is_an_error():
    batch = adapark.NativeBatch(1)
    batch.reset([0])
    cls, args, state = batch.__reduce__()
    state[0]["steps"] = 3
    with pytest.raises(InvalidConfigError, match="pickled lane"):
        cls(*args).__setstate__(state)


def test_initial_k_rejects_per_step_keywords():
    with pytest.raises(InvalidConfigError):
        gym.make("adapark/InitialK-v0", action_mode="eta")


def test_cli_reports_errors_without_a_traceback(capsys):
    from adapark.cli import main

    assert main(["simulate", "--vehicle", "tank"]) == 2
    assert "unknown vehicle preset" in capsys.readouterr().err
    assert main(["simulate", "--vehicle", "4,x"]) == 2
    assert main(["simulate", "--scenario", "nowhere.json"]) == 2


def test_generated_scenario_with_a_blocked_start_is_drawn_again():
    # Obstacles may start right at the car: some draws block the start. Each is replaced by a
    # draw from a seed derived from the episode's, so a long run goes on, and the same seed
    # still gives the same episode.
    generator = {"start_clearance_m": 0.0, "obstacle_x_m": [3.0, 5.0], "obstacle_count": [3, 3]}
    env = gym.make_vec("adapark/Parking-v0", num_envs=32, scenario=generator, vehicle="van")
    first, _ = env.reset(seed=0)
    again, _ = env.reset(seed=0)
    assert np.array_equal(first, again) and np.isfinite(first).all()
    names = {env.native.lane_info(i)["scenario"] for i in range(32)}
    assert len(names) == 32


def test_generator_that_always_blocks_the_start_is_a_scenario_error():
    with pytest.raises(InvalidScenarioError, match="generated scenarios in a row"):
        make(scenario="random", vehicle=(20.0, 4.0))
