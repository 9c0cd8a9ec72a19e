"""Loading trained models as planners (``adapark.policy``)."""

import numpy as np
import pytest
from adapark import InvalidConfigError, policy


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
    obs = np.random.default_rng(0).uniform(0, 5, (16, 26)).astype(np.float32)
    a, _ = pol.predict(obs)
    assert np.all(a >= pol.action_low) and np.all(a <= pol.action_high)
    with pytest.raises(Exception, match="shape"):
        pol.predict(np.zeros(5))
