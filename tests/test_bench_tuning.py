"""``adapark.bench.tuning``: the η sweep behind ``tuned-adaptive``."""

import pytest
from adapark import DEFAULT_ETA
from adapark.bench import BenchConfig, presets, tuning


def test_sweep_picks_the_best_eta_per_preset_from_the_sweep():
    ticks = []
    config = BenchConfig(tuning_episodes=1, progress=False)
    result = tuning.tune_eta(config, lambda: ticks.append(1))
    assert len(ticks) == len(tuning.tuning_jobs(config)[0])
    names = presets()
    assert result["episodes"] == 2 * len(names)
    assert set(result["eta_by_vehicle"]) == set(names)
    assert set(result["success_by_eta"]) == {str(e) for e in tuning.ETA_SWEEP}
    for vehicle, eta in result["eta_by_vehicle"].items():
        rates = result["success_by_vehicle_and_eta"][vehicle]
        assert rates[str(eta)] == max(rates.values())
        # Ties go to the η nearest the paper's.
        tied = [e for e in tuning.ETA_SWEEP if rates[str(e)] == rates[str(eta)]]
        assert abs(eta - DEFAULT_ETA) == min(abs(e - DEFAULT_ETA) for e in tied)
    best = result["success_by_eta"][str(result["eta_m2"])]
    assert best == pytest.approx(max(result["success_by_eta"].values()))
    assert tuning.tune_eta(config) == result
