"""``adapark.bench.episodes``: running a group under a planner, one record per episode."""

from typing import ClassVar

import numpy as np
import pytest
from adapark import DEFAULT_ETA
from adapark.bench import BenchConfig, Planner, episodes, suites
from adapark.bench.groups import build_suites


def small(**kw):
    base = {"episodes": 2, "random_vehicles": 3, "tuning_episodes": 1, "progress": False}
    base.update(kw)
    return BenchConfig(**base)


#: An η near the paper's that float32 actions carry exactly (2^-9 m²).
EXACT_ETA = 2.0**-9


class ConstantEta:
    """A stand-in for a learned policy: η = EXACT_ETA every step."""

    kind = "eta"
    action_mode = "eta"
    env_kwargs: ClassVar[dict] = {}
    provenance: ClassVar[dict] = {}
    action_low = np.zeros(3, dtype=np.float32)
    action_high = np.full(3, 5 * DEFAULT_ETA, dtype=np.float32)

    def predict(self, obs, deterministic=True):
        return np.full((len(obs), 3), EXACT_ETA, dtype=np.float32), None


def test_stepped_constant_eta_policy_is_the_adaptive_planner_bit_for_bit():
    """The Python stepping loop of learned planners adds nothing: with a constant η every
    step it gives the episodes run_to_end gives the adaptive planner with that η."""
    groups = [g for g in build_suites(small(suites=("random",)))]
    for g in groups:
        o1, m1, _ = episodes.run_group(g, Planner("paper", "adaptive", EXACT_ETA))
        o2, m2, _ = episodes.run_group(g, Planner("const", policy=ConstantEta()))
        assert o1 == o2
        assert m1 == m2


def test_episode_rows_flatten_each_episode():
    group = suites.Group(
        "held-out",
        "paper-static",
        "paper-static",
        True,
        ("i20", (4.5, 1.8)),
        ("i20", "L 4.2-4.8 m"),
        (7, 8),
    )
    planner = Planner("paper", "adaptive", DEFAULT_ETA)
    outcomes, metrics, _ = episodes.run_group(group, planner)
    rows = episodes.episode_rows(group, planner, outcomes, metrics)
    assert [r["vehicle_name"] for r in rows] == ["i20", "4.500x1.800"]
    assert [r["length_m"] for r in rows] == [None, 4.5]
    assert [r["seed"] for r in rows] == [7, 8]
    for r, o, m in zip(rows, outcomes, metrics, strict=True):
        assert (r["direction"], r["planner"], r["outcome"]) == ("reverse", "paper", o)
        assert r["steps"] == m["steps"] > 0
        assert all(isinstance(r[f], float) for f in episodes.METRIC_FIELDS)


def test_stacked_policy_state_goes_through_the_blocks_lane_by_lane(stacked_delta_k_model):
    """A frame-stacked policy's state over more lanes than a block: each lane's stack is the
    whole batch's (stacking is per lane), and each block acts as that block alone."""
    from adapark.policy import load_policy

    pol = load_policy(stacked_delta_k_model)
    n = 2 * episodes.PREDICT_BLOCK + 44
    rng = np.random.default_rng(1)
    first, second = rng.uniform(0, 5, (2, n, 26)).astype(np.float32)
    start = rng.random(n) < 0.2
    _, state = episodes.predict_blocks(pol, first)
    actions, state2 = episodes.predict_blocks(pol, second, state, start)
    whole = pol.stack(pol.normalize(second), pol.stack(pol.normalize(first)), start)
    np.testing.assert_array_equal(state2, whole)
    b = slice(episodes.PREDICT_BLOCK, 2 * episodes.PREDICT_BLOCK)
    alone, _ = pol.predict(second[b], state=state[b], episode_start=start[b])
    np.testing.assert_array_equal(actions[b], alone)
    # Unstacked policies are called as before: predict(obs), no state.
    assert episodes.predict_blocks(ConstantEta(), first)[1] is None


def test_every_episode_runs_the_planned_manoeuvre():
    """One parking controller, nothing to choose (``run_group`` takes no ``parking``): every
    parked episode handed over from the approach to the manoeuvre and planned before its
    parked stop, and every other one says in which phase and why it ended unparked."""
    presets = ("city", "i20", "camry", "range-rover")
    static = Planner("static", "static")
    for reverse in (False, True):
        g = suites.Group(
            "t", "paper-static", "paper-static", reverse, presets, presets, (0,) * len(presets)
        )
        outcomes, metrics, _ = episodes.run_group(g, static)
        assert "parked" in outcomes, (reverse, outcomes)
        for o, m in zip(outcomes, metrics, strict=True):
            if o == "parked":
                assert m["plans"] >= 1 and 0 < m["handover_s"] < m["time_to_park_s"], m
                assert (m["failure_phase"], m["failure_cause"]) == (None, None), m
            else:
                assert m["failure_phase"] in ("approach", "manoeuvre"), m
                assert m["failure_cause"] is not None, m
                # Only the manoeuvre plans.
                assert m["plans"] == 0 or m["handover_s"] is not None, m
    with pytest.raises(TypeError, match="parking"):
        episodes.run_group(g, static, parking="planned")
