"""``adapark._rescale``: the one [-1, 1] rescale, shared by training and inference."""

import numpy as np
from adapark._rescale import from_unit
from adapark.policy import LearnedPolicy
from adapark.sb3 import ParkingVecEnv, UnitActionVecEnv


def test_ends_map_onto_the_bounds_and_outside_is_clipped():
    low = np.array([0.0, -0.05], np.float32)
    high = np.array([0.01, 0.05], np.float32)
    got = from_unit([[-1, 1], [0, 0], [-7, 9]], low, high)
    assert got.dtype == np.float32
    np.testing.assert_array_equal(got[0], [low[0], high[1]])
    np.testing.assert_allclose(got[1], [0.005, 0.0], atol=1e-9)
    np.testing.assert_array_equal(got[2], [low[0], high[1]])


class Raw:
    """A model that returns the given unit actions."""

    def __init__(self, actions):
        self.actions = actions

    def predict(self, obs, deterministic=True):
        return self.actions, None


def test_training_wrapper_and_learned_policy_send_the_same_actions():
    unit = np.array([[-0.3, 0.2, 1.5], [0.9, -2.0, 0.0]], np.float32)
    venv = UnitActionVecEnv(ParkingVecEnv(2))
    venv.reset()
    venv.step_async(unit)
    sent = venv.venv._actions
    policy = LearnedPolicy(Raw(unit), "eta", {}, venv.low, venv.high, rescale=True)
    actions, _ = policy.predict(np.zeros((2, 26), np.float32))
    np.testing.assert_array_equal(actions, sent)
