"""Loading trained models as planners (``adapark.policy``)."""

import json

import gymnasium as gym
import numpy as np
import pytest
from adapark import InvalidActionError, InvalidConfigError, policy
from adapark._rescale import from_unit


def test_missing_model_is_an_error(tmp_path):
    with pytest.raises(InvalidConfigError, match="no such file"):
        policy.load_policy(tmp_path / "none.zip")


def test_bad_sidecar_json_is_an_error(tmp_path):
    (tmp_path / "m.zip").write_bytes(b"not a zip")
    (tmp_path / "m.json").write_text("{")
    with pytest.raises(InvalidConfigError, match=r"m\.json"):
        policy.load_policy(tmp_path / "m.zip")


def test_unloadable_model_is_an_error(tmp_path):
    (tmp_path / "m.zip").write_bytes(b"not a zip")
    with pytest.raises(InvalidConfigError, match="cannot be loaded"):
        policy.load_policy(tmp_path / "m.zip")


def test_sidecar_names():
    assert policy.sidecar(policy.Path("a/b.zip"), ".json") == policy.Path("a/b.json")


@pytest.mark.parametrize("planner", sorted(policy.SHIPPED_MODELS))
def test_shipped_models_load_and_act_in_bounds(planner):
    path = policy.shipped_model(planner)
    if path is None:
        pytest.skip(f"no {planner} model ships in this checkout")
    pol = policy.load_policy(path)
    assert pol.provenance["command"] and pol.provenance["seed"] is not None
    # Unstacked (trained before frame_stack existed, or with frame_stack 1): no state.
    assert pol.provenance.get("frame_stack", 1) == 1 and pol.frame_stack == 1
    obs = np.random.default_rng(0).uniform(0, 5, (16, 26)).astype(np.float32)
    a, state = pol.predict(obs)
    assert state is None
    assert np.all(a >= pol.action_low) and np.all(a <= pol.action_high)
    with pytest.raises(Exception, match="shape"):
        pol.predict(np.zeros(5))
    # Its env runs as its JSON says, with no parking controller named (the core refuses the
    # reactive one since v0.2.0; learned-delta-k-planned's JSON names the planned one).
    assert "parking" not in json.dumps(pol.env_kwargs)
    env = gym.make(pol.env_id, **pol.env_kwargs, scenario="paper-static")
    obs, _ = env.reset(seed=0)
    env.step(pol.predict(obs)[0])
    env.close()
    # Every shipped model but learned-delta-k-planned was trained before v0.2.0, on the
    # reactive controller; rl-steer ran none (it steers itself).
    assert pol.trained_on_reactive == (planner not in ("learned-delta-k-planned", "rl-steer"))


@pytest.mark.parametrize(
    ("meta", "reactive"),
    [
        ({}, True),  # no JSON: a model from before v0.2.0
        ({"format": "adapark-model/1", "config": {"kind": "eta"}}, True),
        ({"format": "adapark-model/1", "config": {"parking": "reactive"}}, True),
        ({"format": "adapark-model/1", "config": {"parking": "planned"}}, False),
        (
            {
                "format": "adapark-model/1",
                "env_kwargs": {"config": {"planner": {"parking": "planned"}}},
            },
            False,
        ),
        ({"format": "adapark-model/2", "config": {"kind": "eta"}}, False),
        ({"format": "adapark-model/2", "config": {"parking": "reactive"}}, True),
    ],
)
def test_trained_on_reactive_reads_the_models_json(meta, reactive):
    assert policy.trained_on_reactive(meta) is reactive


def test_a_models_parking_controller_never_reaches_its_env(tmp_path):
    """A JSON from before v0.2.0 that names the parking controller in its env keywords
    (``config.planner.parking``, ``"reactive"`` refused by the core now): loading drops that
    key and only that, so its env runs; the JSON still says what it was trained with."""
    import shutil

    path = policy.shipped_model("learned-delta-k")
    if path is None:
        pytest.skip("no learned-delta-k model ships in this checkout")
    for suffix in (".zip", ".vecnormalize.pkl"):
        shutil.copy(policy.sidecar(path, suffix), tmp_path / f"m{suffix}")
    meta = json.loads(policy.sidecar(path, ".json").read_text())
    meta["env_kwargs"]["config"] = {
        "planner": {"parking": "reactive", "avoid_threshold_factor": 1.5},
        "max_ticks": 600,
    }
    (tmp_path / "m.json").write_text(json.dumps(meta))
    pol = policy.load_policy(tmp_path / "m.zip")
    assert pol.env_kwargs["config"] == {
        "planner": {"avoid_threshold_factor": 1.5},
        "max_ticks": 600,
    }
    assert pol.trained_on_reactive
    env = gym.make(pol.env_id, **pol.env_kwargs)
    env.reset(seed=0)
    assert env.spec.kwargs["config"]["planner"] == {"avoid_threshold_factor": 1.5}
    env.close()
    with pytest.raises(InvalidConfigError, match=r"planner\.parking: the reactive parking"):
        gym.make(pol.env_id, **meta["env_kwargs"]).reset(seed=0)
    # Nothing left but the parking controller: no config at all. (Its training config, which
    # says "reactive", still tells what it was trained with.)
    meta["env_kwargs"]["config"] = {"planner": {"parking": "planned"}}
    (tmp_path / "m.json").write_text(json.dumps(meta))
    pol = policy.load_policy(tmp_path / "m.zip")
    assert "config" not in pol.env_kwargs and pol.trained_on_reactive


def test_stacked_observations_at_inference_are_vecframestacks(stacked_delta_k_model):
    """``predict``'s state is, step by step and bit for bit, the observation that training's
    ``VecFrameStack(VecNormalize(...))`` gives the model, through episode ends (zeros, then the
    first observation); its actions are the model's on that observation."""
    from adapark.sb3 import ParkingVecEnv, UnitActionVecEnv
    from stable_baselines3.common.vec_env import VecFrameStack, VecNormalize

    pol = policy.load_policy(stacked_delta_k_model)
    assert pol.frame_stack == 3
    lanes = ParkingVecEnv(4, action_mode="delta_k", vehicle="random", max_episode_steps=7)
    pkl = policy.sidecar(stacked_delta_k_model, ".vecnormalize.pkl")
    norm = VecNormalize.load(str(pkl), UnitActionVecEnv(lanes))
    norm.training, norm.norm_reward = False, False
    ref = VecFrameStack(norm, 3)
    ref.seed(5)
    stacked = ref.reset()
    state, start, ended = None, None, 0
    for _ in range(20):
        actions, state = pol.predict(norm.get_original_obs(), state=state, episode_start=start)
        np.testing.assert_array_equal(state, stacked)
        unit, _ = pol.model.predict(stacked, deterministic=True)
        expected = np.clip(
            from_unit(unit, pol.action_low, pol.action_high), pol.action_low, pol.action_high
        )
        np.testing.assert_array_equal(actions, expected)
        stacked, _, start, _ = ref.step(unit)
        ended += int(start.sum())
    assert ended >= 8  # every lane went through at least two episode ends


def test_stacked_policy_state_must_fit(stacked_delta_k_model, tmp_path):
    pol = policy.load_policy(stacked_delta_k_model)
    obs = np.zeros(26, dtype=np.float32)
    a, state = pol.predict(obs)
    assert a.shape == (3,) and state.shape == (1, 78)
    with pytest.raises(InvalidActionError, match=r"state must be .* shape \(2, 78\)"):
        pol.predict(np.zeros((2, 26), dtype=np.float32), state=state)
    # A JSON whose frame_stack does not fit the model's input is an error naming it.
    for suffix in (".zip", ".vecnormalize.pkl"):
        (tmp_path / f"m{suffix}").write_bytes(
            policy.sidecar(stacked_delta_k_model, suffix).read_bytes()
        )
    meta = json.loads(policy.sidecar(stacked_delta_k_model, ".json").read_text())
    (tmp_path / "m.json").write_text(json.dumps({**meta, "frame_stack": 2}))
    with pytest.raises(InvalidConfigError, match="frame_stack 2"):
        policy.load_policy(tmp_path / "m.zip")
    # Without its JSON the model's input tells.
    (tmp_path / "m.json").unlink()
    assert policy.load_policy(tmp_path / "m.zip").frame_stack == 3
