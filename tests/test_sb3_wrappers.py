"""``adapark.sb3.wrappers``: several VecEnvs as one, and actions in [-1, 1]."""

import numpy as np
import pytest
from adapark import InvalidConfigError
from adapark.sb3 import ConcatVecEnv, ParkingVecEnv, UnitActionVecEnv


def test_concat_vec_env_lanes_are_the_lanes_of_its_parts():
    kw = {"scenario": "paper-static", "vehicle": "random"}
    whole = ParkingVecEnv(5, **kw)
    parts = ConcatVecEnv([ParkingVecEnv(2, **kw), ParkingVecEnv(3, **kw)])
    assert parts.num_envs == 5
    whole.seed(7)
    parts.seed(7)
    a, b = whole.reset(), parts.reset()
    np.testing.assert_array_equal(a, b)
    rng = np.random.default_rng(0)
    for _ in range(30):
        act = rng.uniform(0, 0.01, (5, 3)).astype(np.float32)
        whole.step_async(act)
        parts.step_async(act)
        (o1, r1, d1, _), (o2, r2, d2, _) = whole.step_wait(), parts.step_wait()
        np.testing.assert_array_equal(o1, o2)
        np.testing.assert_array_equal(r1, r2)
        np.testing.assert_array_equal(d1, d2)
    assert parts.get_attr("vehicle", [1, 3]) == [whole.get_attr("vehicle", [1])[0]] * 2
    with pytest.raises(InvalidConfigError, match="action spaces differ"):
        ConcatVecEnv([ParkingVecEnv(1), ParkingVecEnv(1, action_mode="steer")])


def test_unit_actions_map_onto_the_box():
    venv = UnitActionVecEnv(ParkingVecEnv(2))
    assert venv.action_space.low.tolist() == [-1.0] * 3
    np.testing.assert_allclose(venv.low, 0.0)
    venv.reset()
    venv.step_async(np.array([[-1, 0, 1], [5, -5, 0]], dtype=np.float32))
    sent = venv.venv._actions
    np.testing.assert_allclose(sent[0], [0.0, venv.high[1] / 2, venv.high[2]], rtol=1e-6)
    np.testing.assert_allclose(sent[1], [venv.high[0], 0.0, venv.high[2] / 2], rtol=1e-6)
