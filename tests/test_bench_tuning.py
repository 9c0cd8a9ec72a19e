"""``adapark.bench.tuning``: ``tuned-eta``'s η sweep and ``tuned-adaptive``'s K and η search."""

import json

import pytest
from adapark import DEFAULT_ETA, bench
from adapark._adapark import DEFAULT_ETA_MAX, INITIAL_K_RANGE
from adapark.bench import BenchConfig, presets, tuning
from adapark.distributed import LocalExecutor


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


def test_tuned_adaptive_is_deterministic_in_bounds_and_within_its_budget():
    ticks = []
    config = BenchConfig(tuning_episodes=1, progress=False)
    result = tuning.tune_initial_k(config, lambda: ticks.append(1))
    assert len(ticks) == tuning.tuning_job_count(config, ("tuned-adaptive",))
    budget = len(tuning.GRID) + len(tuning.REFINE_STEPS) * tuning.MOVES_PER_ROUND
    assert result["budget_settings_per_preset"] == budget == 34
    assert result["episodes"] == budget * 2 * len(presets())
    lo, hi = INITIAL_K_RANGE
    for vehicle, setting in result["setting_by_vehicle"].items():
        assert len(setting) == 6 and all(lo <= k <= hi for k in setting[:3])
        assert all(0.0 <= e <= DEFAULT_ETA_MAX for e in setting[3:])
        # The search keeps a setting within one standard error of the grid's best (n = 2).
        grid = result["grid_success_by_vehicle"][vehicle]
        assert len(grid) == 18
        assert result["tuning_success_by_vehicle"][vehicle] >= max(grid.values()) - 0.5
    assert tuning.tune_initial_k(config) == result


def test_the_one_standard_error_rule_prefers_the_paper_s_setting_within_noise():
    far = (0.35, 0.35, 0.35, 0.0, 0.0, 0.0)
    paper = (1.0, 1.0, 1.0, DEFAULT_ETA, DEFAULT_ETA, DEFAULT_ETA)
    # Far parks 3 episodes that paper does not, paper 1 that far does not: 2 <= sqrt(4).
    a = [True] * 94 + [True, True, True, False] + [False, False]
    b = [True] * 94 + [False, False, False, True] + [False, False]
    assert tuning._pick([far, paper], [a, b]) == 1
    # Far parks 9 more, none fewer: 9 > sqrt(9), far wins.
    a = [True] * 99 + [False]
    b = [True] * 90 + [False] * 10
    assert tuning._pick([far, paper], [a, b]) == 0
    assert tuning._clearly_better(a, b) and not tuning._clearly_better(b, a)


class RecordingExecutor(LocalExecutor):
    def __init__(self):
        self.jobs = []

    def map(self, fn, jobs, context, tick=None):
        self.jobs.extend(jobs)
        return super().map(fn, jobs, context, tick)


def test_tuned_baselines_never_see_an_evaluation_seed(tmp_path):
    suite = tmp_path / "mine.json"
    suite.write_text(json.dumps({"seeds": [1, 2, bench.TUNING_SEED0 - 1], "vehicles": ["van"]}))
    config = BenchConfig(
        planners=("tuned-eta", "tuned-adaptive", "oracle"),
        suite_files=(str(suite),),
        episodes=2,
        random_vehicles=3,
        tuning_episodes=2,
        out_dir=str(tmp_path / "out"),
        plots=False,
        progress=False,
    )
    executor = RecordingExecutor()
    bench.run(config, executor=executor)
    tuned = [j for j in executor.jobs if j.group.suite == "tuning"]
    evaluated = [j for j in executor.jobs if j.group.suite != "tuning"]
    assert tuned and evaluated
    # Every tuning job ran before the first evaluation job.
    assert executor.jobs[: len(tuned)] == tuned
    tuning_seeds = {j.group.seeds[i] for j in tuned for i in j.lanes}
    evaluation_seeds = {j.group.seeds[i] for j in evaluated for i in j.lanes}
    assert {j.group.suite for j in evaluated} == {*bench.SUITES, "mine"}
    assert not tuning_seeds & evaluation_seeds
    assert all(
        bench.TUNING_SEED0 <= s < bench.TUNING_SEED0 + bench.TUNING_SEED_SPAN for s in tuning_seeds
    )


def test_every_job_of_a_bench_runs_the_planned_manoeuvre(tmp_path):
    """The tuning, every row and the oracle's settings all run the one parking controller,
    the planned manoeuvre: every parked episode of every job made a plan after its hand-over.
    Nothing is chosen, so neither the jobs, the config nor the report name a controller."""

    class Metrics(RecordingExecutor):
        def __init__(self):
            super().__init__()
            self.episodes = []

        def map(self, fn, jobs, context, tick=None):
            results = super().map(fn, jobs, context, tick)
            self.episodes += [(o, m) for os, ms in results for o, m in zip(os, ms, strict=True)]
            return results

    config = BenchConfig(
        planners=("static", "tuned-adaptive", "oracle"),
        suites=("random",),
        episodes=1,
        random_vehicles=1,
        tuning_episodes=1,
        out_dir=str(tmp_path / "out"),
        plots=False,
        progress=False,
    )
    assert not hasattr(config, "parking")
    executor = Metrics()
    report = bench.run(config, executor=executor)
    assert {j.group.suite for j in executor.jobs} == {"tuning", "random"}
    assert not any(hasattr(j, "parking") for j in executor.jobs)
    assert "parking" not in report["config"] and report["notes"] == []
    assert "Parking controller" not in (tmp_path / "out" / "bench.md").read_text()
    parked = [m for o, m in executor.episodes if o == "parked"]
    assert len(executor.episodes) > len(parked) > 0
    assert all(m["plans"] >= 1 and m["handover_s"] is not None for m in parked)
