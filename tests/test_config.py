"""``adapark._config``: the ``vehicle`` keyword, here a user's own car given by its fields (the
fields left out from the nearest preset) wherever a vehicle is taken."""

import json
import re

import adapark
import gymnasium as gym
import numpy as np
import pytest
from adapark import InvalidVehicleError, _adapark, _config
from adapark.train.config import vehicle_choices

#: A real car's data sheet: wheelbase, overhangs, width and steering angle.
REAL_CAR = {
    "wheelbase_m": 2.8,
    "front_overhang_m": 0.96,
    "rear_overhang_m": 0.929,
    "width_m": 1.942,
    "max_steer_rad": 0.75,
}


def check_real_car(spec):
    assert spec["length_m"] == 4.689
    assert spec["width_m"] == 1.942
    assert spec["wheelbase_m"] == 2.8
    assert spec["rear_overhang_m"] == 0.929
    front = spec["length_m"] - spec["wheelbase_m"] - spec["rear_overhang_m"]
    assert front == pytest.approx(0.96, abs=1e-12)
    assert spec["max_steer_rad"] == 0.75
    assert spec["name"] == "custom-4.689x1.942"


def run_parking(env, seed):
    """Observations, rewards and the last info of one episode under constant η."""
    obs, info = env.reset(seed=seed)
    check_real_car(info["vehicle"])
    out = [obs]
    action = np.full(3, adapark.DEFAULT_ETA, np.float32)
    while True:
        obs, reward, terminated, truncated, info = env.step(action)
        out.append(np.append(obs, reward))
        if terminated or truncated:
            return out, info


def test_a_real_car_parks_in_the_parking_env_and_repeats():
    env = gym.make("adapark/Parking-v0", scenario="empty", vehicle=REAL_CAR)
    obs, _ = env.reset(seed=0)
    assert obs[23] == pytest.approx(4.689) and obs[24] == pytest.approx(1.942)
    a, info = run_parking(env, seed=5)
    assert info["outcome"] == "parked"
    b, _ = run_parking(gym.make("adapark/Parking-v0", scenario="empty", vehicle=REAL_CAR), 5)
    assert len(a) == len(b) and all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))


def test_a_real_car_in_initial_k_and_simulate():
    env = gym.make("adapark/InitialK-v0", scenario="empty", vehicle=REAL_CAR)
    _, info = env.reset(seed=0)
    check_real_car(info["vehicle"])
    action = np.array([1.0, 1.0, 1.0, adapark.DEFAULT_ETA, adapark.DEFAULT_ETA, 0.0], np.float32)
    _obs, _reward, terminated, truncated, info = env.step(action)
    assert terminated or truncated
    result = adapark.simulate("empty", REAL_CAR, seed=3)
    check_real_car(result["vehicle"])
    assert result["outcome"] == "parked"
    again = adapark.simulate("empty", REAL_CAR, seed=3)
    assert again["metrics"] == result["metrics"]
    assert np.array_equal(again["trace"]["x_m"], result["trace"]["x_m"])
    # The mapping's JSON text is the same vehicle.
    text = adapark.simulate("empty", json.dumps(REAL_CAR), seed=3)
    assert text["metrics"] == result["metrics"]


def test_vector_envs_take_a_mapping():
    envs = gym.make_vec("adapark/Parking-v0", num_envs=2, scenario="empty", vehicle=REAL_CAR)
    obs, _ = envs.reset(seed=0)
    assert np.allclose(obs[:, 23], 4.689) and np.allclose(obs[:, 24], 1.942)
    check_real_car(envs.unwrapped.native.lane_info(0)["vehicle"])
    # lane_vehicle gives back a value the vehicle keyword takes.
    assert _adapark.vehicle_spec(envs.unwrapped.lane_vehicle(1))["length_m"] == 4.689
    envs.unwrapped.set_vehicle({"length_m": 4.0, "width_m": 1.7, "name": "small"}, lanes=[1])
    envs.reset(seed=1)
    assert envs.unwrapped.native.lane_info(1)["vehicle"]["name"] == "small"
    check_real_car(envs.unwrapped.native.lane_info(0)["vehicle"])
    envs.reset(seed=2, options={"vehicle": REAL_CAR})
    check_real_car(envs.unwrapped.native.lane_info(1)["vehicle"])
    envs.close()
    ik = gym.make_vec("adapark/InitialK-v0", num_envs=2, scenario="empty", vehicle=REAL_CAR)
    obs, _ = ik.reset(seed=0)
    check_real_car(ik.unwrapped.native.lane_info(1)["vehicle"])
    ik.close()


def test_a_list_mixes_names_pairs_and_mappings():
    env = gym.make("adapark/Parking-v0", scenario="empty", vehicle=["city", (4.5, 1.8), REAL_CAR])
    seen = {env.reset(seed=s)[1]["vehicle"]["name"] for s in range(24)}
    assert seen == {"city", "custom-4.5x1.8", "custom-4.689x1.942"}
    _, info = env.reset(seed=0, options={"vehicle": {**REAL_CAR, "name": "mine"}})
    assert info["vehicle"]["name"] == "mine"


def test_the_fields_left_out_come_from_the_nearest_preset():
    pair = _adapark.vehicle_spec((5.1, 2.2))
    assert _adapark.vehicle_spec({"length_m": 5.1, "width_m": 2.2}) == pair
    slow = _adapark.vehicle_spec({"length_m": 5.1, "width_m": 2.2, "cruise_speed_m_s": 0.8})
    assert slow == {**pair, "cruise_speed_m_s": 0.8}
    # A wheelbase alone: the overhangs share the rest in the preset's proportion.
    wb = _adapark.vehicle_spec({"length_m": 5.1, "width_m": 2.2, "wheelbase_m": 3.0})
    front = wb["length_m"] - wb["wheelbase_m"] - wb["rear_overhang_m"]
    pair_front = pair["length_m"] - pair["wheelbase_m"] - pair["rear_overhang_m"]
    assert wb["wheelbase_m"] == 3.0
    assert wb["rear_overhang_m"] / front == pytest.approx(pair["rear_overhang_m"] / pair_front)
    # A complete specification is taken as it is.
    golf = _adapark.vehicle_spec("golf")
    assert _adapark.vehicle_spec(golf) == golf
    assert _adapark.vehicle_spec(json.dumps(golf)) == golf


def test_a_mapping_resolves_to_its_json_text():
    a = _config.resolve_vehicle(REAL_CAR)
    b = _config.resolve_vehicle(dict(reversed(list(REAL_CAR.items()))))
    assert a == b and hash(a) == hash(b)
    assert isinstance(a.first, str) and json.loads(a.first) == REAL_CAR
    assert not a.random and a.max_aspect == pytest.approx(4.689 / 1.942)
    assert _config.vehicle_label(a.first) == "custom-4.689x1.942"
    assert _config.vehicle_label(_config.resolve_vehicle({**REAL_CAR, "name": "x"}).first) == "x"
    assert _config.vehicle_label((4.5, 1.8)) == "4.5x1.8 m"
    assert _config.vehicle_label("golf") == "golf"
    # numpy numbers are numbers.
    c = _config.resolve_vehicle({**REAL_CAR, "width_m": np.float64(1.942)})
    assert c == a
    mixed = vehicle_choices(["i20", [4.5, 1.8], REAL_CAR], seed=0)
    assert _config.resolve_vehicle(mixed).choices[2] == a.first


@pytest.mark.parametrize(
    ("change", "match"),
    [
        ({"colour": "red"}, "colour is not a vehicle field"),
        ({"width_m": None}, "width_m must be a number"),
        ({"width_m": "1.9"}, "width_m must be a number"),
        ({"width_m": True}, "width_m must be a number"),
        ({"width_m": [1.9]}, "width_m must be a number"),
        ({"max_steer_rad": float("nan")}, "max_steer_rad must be finite"),
        ({"max_steer_rad": 1.5}, "max_steer_rad must be between 0.05 and 1.2 rad, got 1.5"),
        ({"cruise_speed_m_s": 0.0}, "cruise_speed_m_s must be between"),
        ({"max_steer_rate_rad_s": -1}, "max_steer_rate_rad_s must be positive"),
        ({"width_m": 9.0}, "width_m must be"),
        ({"wheelbase_m": -2.8}, "wheelbase_m must be positive"),
        ({"front_overhang_m": -0.1}, "front_overhang_m must be >= 0"),
        ({"name": 7}, "name must be a string"),
        (
            {"length_m": 4.7},
            "length_m 4.7 m differs from wheelbase_m + rear_overhang_m + front_overhang_m",
        ),
    ],
)
def test_bad_fields_are_named(change, match):
    bad = {**REAL_CAR, **change}
    match = re.escape(match)
    with pytest.raises(InvalidVehicleError, match=match):
        gym.make("adapark/Parking-v0", vehicle=bad)
    with pytest.raises(InvalidVehicleError, match=match):
        adapark.simulate("empty", bad)
    with pytest.raises(InvalidVehicleError, match=match):
        gym.make_vec("adapark/Parking-v0", num_envs=2, vehicle=["i20", bad])


@pytest.mark.parametrize(
    ("vehicle", "match"),
    [
        ({"length_m": 4.5}, "width_m is missing"),
        ({"width_m": 1.8}, "length_m is missing"),
        ({"width_m": 1.8, "wheelbase_m": 2.7, "rear_overhang_m": 0.9}, "length_m is missing"),
        ({1: 2}, "named by strings"),
        ({"width_m": 1.8, "length_m": 4.5, "wheelbase_m": 4.6}, "wheelbase_m .* not shorter"),
        (
            {"width_m": 1.8, "length_m": 3, "rear_overhang_m": 2, "front_overhang_m": 1.5},
            "leaves wheelbase_m",
        ),
    ],
)
def test_missing_and_impossible_fields_are_named(vehicle, match):
    with pytest.raises(InvalidVehicleError, match=match):
        _config.resolve_vehicle(vehicle)
    with pytest.raises(InvalidVehicleError, match=match):
        _adapark.NativeBatch(1, vehicle=vehicle)
    env = gym.make("adapark/Parking-v0")
    with pytest.raises(InvalidVehicleError, match=match):
        env.reset(seed=0, options={"vehicle": vehicle})
