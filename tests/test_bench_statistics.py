"""``adapark.bench.statistics``: Wilson intervals and the rows of the table."""

import pytest
from adapark.bench import statistics


def test_wilson_interval_known_values():
    lo, hi = statistics.wilson(5, 10)
    assert lo == pytest.approx(0.2366, abs=1e-4) and hi == pytest.approx(0.7634, abs=1e-4)
    assert statistics.wilson(0, 10)[0] == 0.0 and statistics.wilson(10, 10)[1] == 1.0
    assert statistics.wilson(0, 0) == (0.0, 0.0)


def episode(vehicle, outcome, steps, clearance, error):
    return {
        "suite": "paper",
        "planner": "p",
        "vehicle": vehicle,
        "outcome": outcome,
        "steps": steps,
        "min_clearance_m": clearance,
        "path_length_m": 10.0,
        "final_position_error_m": error,
        "final_heading_error_rad": 0.0,
        "steering_effort_rad": 1.0,
    }


def test_aggregate_rates_and_means_per_vehicle_and_all():
    eps = [
        episode("i20", "parked", 100, 0.5, 0.1),
        episode("i20", "collision", 40, 0.0, 3.0),
        episode("van", "parked", 300, 0.3, 0.3),
    ]
    rows = {r["vehicle"]: r for r in statistics.aggregate(eps, dt_s=0.05)}
    assert set(rows) == {"i20", "van", "all"}
    i20, every = rows["i20"], rows["all"]
    assert (i20["n"], i20["parked"], i20["collision"], i20["timeout"]) == (2, 0.5, 0.5, 0.0)
    assert i20["parked_ci95"] == [round(x, 4) for x in statistics.wilson(1, 2)]
    # Time to park and final errors over the parked episodes only; clearance over all.
    assert i20["time_to_park_s"] == pytest.approx(100 * 0.05)
    assert i20["final_position_error_m"] == pytest.approx(0.1)
    assert i20["min_clearance_m"] == pytest.approx(0.25)
    assert every["n"] == 3 and every["time_to_park_s"] == pytest.approx(200 * 0.05)
    none_parked = statistics.aggregate([episode("i20", "timeout", 9, 0.1, 1.0)], 0.05)
    assert none_parked[0]["time_to_park_s"] is None
    assert none_parked[0]["final_position_error_m"] is None
