"""The native vector env batches the metrics of ended lanes in one pass per key; the result is
what Gymnasium's ``VectorEnv._add_info`` builds lane by lane."""

import gymnasium as gym
import numpy as np
from adapark.envs._infos import grouped_info


def lane_by_lane(env, values, lanes):
    infos = {}
    for lane, value in zip(lanes, values, strict=True):
        infos = env._add_info(infos, {"metrics": value}, lane)
    return infos


def assert_same(a, b):
    assert list(a) == list(b)
    for key in a:
        if isinstance(a[key], dict):
            assert_same(a[key], b[key])
            continue
        assert isinstance(b[key], np.ndarray)
        assert a[key].dtype == b[key].dtype, key
        assert a[key].shape == b[key].shape, key
        if a[key].dtype == object:
            assert all(x == y for x, y in zip(a[key], b[key], strict=True)), key
        else:
            assert np.array_equal(a[key], b[key]), key


def grouped(env, values, lanes):
    mask = np.zeros(env.num_envs, dtype=np.bool_)
    mask[lanes] = True
    return {"metrics": grouped_info(values, lanes, env.num_envs), "_metrics": mask}


def test_grouped_metrics_are_gymnasiums_lane_by_lane_infos():
    env = gym.make_vec("adapark/Parking-v0", num_envs=6, scenario="paper-static")
    env.reset(seed=0)
    metrics = [env.unwrapped.native.metrics(i) for i in range(6)]
    # A collision names the body (a str where other lanes have None).
    metrics[3] = {**metrics[3], "collided_with": "a wall", "steps": 17}
    for lanes in ([0], [1, 3, 4], [0, 1, 2, 3, 4, 5], [3, 5]):
        values = [metrics[i] for i in lanes]
        assert_same(grouped(env, values, lanes), lane_by_lane(env, values, lanes))
    env.close()


def test_grouped_infos_of_every_value_kind():
    env = gym.make_vec("adapark/Parking-v0", num_envs=5, scenario="paper-static")
    values = [
        {
            "f": 0.5 * i,
            "i": i,
            "b": i % 2 == 0,
            "n": np.float32(i),
            "a": np.arange(3) * i,
            "o": None if i else "x",
            "l": [i, i + 1],
            "d": {"x": float(i), "y": {"z": i}},
        }
        for i in range(3)
    ]
    lanes = [0, 2, 4]
    assert_same(grouped(env, values, lanes), lane_by_lane(env, values, lanes))
    env.close()
