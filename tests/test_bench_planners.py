"""``adapark.bench.planners``: the rows of the table, resolved from names."""

import pytest
from adapark import DEFAULT_ETA, InvalidConfigError
from adapark.bench import BenchConfig, planners, preset_lengths


def test_heuristics_resolve_in_the_order_given():
    config = BenchConfig(planners=("paper-adaptive", "static"), progress=False)
    rows, notes = planners.resolve_planners(config, tuning=None)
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


def test_tuned_adaptive_takes_the_eta_of_the_nearest_preset():
    tuning = {"eta_m2": 0.002, "eta_by_vehicle": {"city": 0.004, "van": 0.001}}
    config = BenchConfig(planners=("tuned-adaptive",), progress=False)
    (tuned,), _ = planners.resolve_planners(config, tuning)
    assert tuned.eta_for("city") == 0.004 and tuned.eta_for("van") == 0.001
    lengths = preset_lengths()
    assert tuned.eta_for((lengths["city"] + 0.05, 1.7)) == 0.004
    assert tuned.eta_for((lengths["van"] + 1.0, 2.0)) == 0.001
    with pytest.raises(InvalidConfigError, match="needs the η sweep"):
        planners.resolve_planners(config, None)


def test_unknown_planner_and_missing_model_are_errors():
    with pytest.raises(InvalidConfigError, match="unknown planner"):
        planners.resolve_planners(BenchConfig(planners=("nonsense",)), None)
    with pytest.raises(InvalidConfigError, match="no such file"):
        planners.resolve_planners(BenchConfig(planners=(), extra={"x": "/no/such.zip"}), None)
