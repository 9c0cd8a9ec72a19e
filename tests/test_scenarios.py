"""User scenarios whose obstacles are non-convex polygons (L- and U-shaped buildings)."""

import json

import adapark
import gymnasium as gym
import pytest
from adapark import _adapark

# Above the lane beside the start of the embedded "empty" road, its long arm facing the car.
L_SHAPE = [[2.0, 10.0], [7.0, 10.0], [7.0, 11.8], [6.6, 11.8], [6.6, 10.4], [2.0, 10.4]]


def l_scenario(points=L_SHAPE):
    data = json.loads(adapark.scenario_json("empty"))
    data["name"] = "l-shape"
    data["obstacles"] = [
        {"name": "L-shaped building", "shape": {"kind": "polygon", "points": points}}
    ]
    return data


def test_an_l_shaped_obstacle_validates_and_round_trips():
    text = _adapark.validate_scenario(json.dumps(l_scenario()), "l.json")
    parsed = json.loads(text)
    assert parsed["obstacles"][0]["shape"] == {"kind": "polygon", "points": L_SHAPE}
    assert _adapark.validate_scenario(text, "again") == text


def test_an_episode_runs_with_the_l_split_into_two_convex_bodies():
    result = adapark.simulate(json.dumps(l_scenario()), "i20", "{}", 0)
    # The L stands above the lane: the car passes below its arm and parks.
    assert result["outcome"] == "parked"
    parts = [b for b in result["bodies"] if b["name"] == "L-shaped building"]
    assert len(parts) == 2
    assert all(b["obstacle"] and b["kind"] == "polygon" for b in parts)
    env = gym.make("adapark/Parking-v0", scenario=l_scenario())
    env.reset(seed=0)
    outcomes = []
    for _ in range(20):
        _, _, terminated, truncated, info = env.step(env.action_space.sample())
        outcomes.append(info["outcome"])
        if terminated or truncated:
            break
    env.close()
    assert "collision" not in outcomes


@pytest.mark.parametrize(
    ("points", "words"),
    [
        ([[2.0, 10.0], [4.0, 11.5], [4.0, 10.0], [2.0, 11.5]], "simple polygon"),
        ([[2.0, 10.0], [3.0, 10.0], [3.0, 10.0], [2.0, 11.0]], "repeat a vertex"),
        (
            [[2.0, 10.0], [7.0, 10.0], [7.0, 11.8], [6.95, 11.8], [6.95, 10.4], [2.0, 10.4]],
            "thin",
        ),
    ],
    ids=["bow-tie", "repeated-vertex", "thin-arm"],
)
def test_a_bad_polygon_names_the_field(points, words):
    with pytest.raises(adapark.InvalidScenarioError) as error:
        _adapark.validate_scenario(json.dumps(l_scenario(points)), "bad.json")
    message = str(error.value)
    assert "bad.json" in message and "obstacles[0].shape.points" in message
    assert words in message
