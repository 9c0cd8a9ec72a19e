"""``adapark.bench.planners``: the rows of the table, resolved from names."""

import pickle

import pytest
from adapark import DEFAULT_ETA, InvalidConfigError
from adapark.bench import planners, preset_lengths
from adapark.bench.jobs import PortablePlanner


def test_heuristics_resolve_in_the_order_given():
    names = ("paper-adaptive", "static")
    rows, notes = planners.resolve_planners(names, tuning=None)
    assert [(p.name, p.variant, p.eta, p.learned) for p in rows] == [
        ("paper-adaptive", "adaptive", DEFAULT_ETA, False),
        ("static", "static", 0.0, False),
    ]
    assert notes == []
    assert rows[0].describe() == {
        "name": "paper-adaptive",
        "variant": "adaptive",
        "eta_m2": DEFAULT_ETA,
    }


def test_tuned_eta_takes_the_eta_of_the_nearest_preset():
    tuning = {"tuned-eta": {"eta_m2": 0.002, "eta_by_vehicle": {"city": 0.004, "van": 0.001}}}
    names = ("tuned-eta",)
    (tuned,), _ = planners.resolve_planners(names, tuning)
    assert tuned.eta_for("city") == 0.004 and tuned.eta_for("van") == 0.001
    lengths = preset_lengths()
    assert tuned.eta_for((lengths["city"] + 0.05, 1.7)) == 0.004
    assert tuned.eta_for((lengths["van"] + 1.0, 2.0)) == 0.001
    assert tuned.setting_for("van") == (1.0, 1.0, 1.0, 0.001, 0.001, 0.001)
    with pytest.raises(InvalidConfigError, match="needs the η sweep"):
        planners.resolve_planners(names, None)


def test_tuned_adaptive_takes_the_setting_of_the_nearest_preset():
    city, van = [0.5, 0.6, 0.7, 0.0, 0.0, 0.0], [1.2, 1.0, 0.8, 0.004, 0.004, 0.004]
    tuning = {"tuned-adaptive": {"setting_by_vehicle": {"city": city, "van": van}}}
    names = ("tuned-adaptive",)
    (tuned,), _ = planners.resolve_planners(names, tuning)
    lengths = preset_lengths()
    assert tuned.setting_for("city") == tuple(city)
    assert tuned.setting_for((lengths["city"] + 0.05, 1.7)) == tuple(city)
    assert tuned.setting_for((lengths["van"] + 1.0, 2.0)) == tuple(van)
    assert tuned.describe()["initial_k_and_eta_m2"] == {"city": city, "van": van}
    # A job carries the table to its worker.
    portable = PortablePlanner.of(tuned)
    assert pickle.loads(pickle.dumps(portable)).planner().setting_for("van") == tuple(van)
    with pytest.raises(InvalidConfigError, match="needs the K and η tuning"):
        planners.resolve_planners(names, {})
    with pytest.raises(InvalidConfigError, match="oracle is not a planner"):
        planners.resolve_planners(("oracle",), None)
    with pytest.raises(InvalidConfigError, match="names the oracle's row"):
        planners.resolve_planners((), None, {"oracle": "m.zip"})


def test_unknown_planner_and_missing_model_are_errors():
    with pytest.raises(InvalidConfigError, match="unknown planner"):
        planners.resolve_planners(("nonsense",), None)
    with pytest.raises(InvalidConfigError, match="no such file"):
        planners.resolve_planners((), None, {"x": "/no/such.zip"})
