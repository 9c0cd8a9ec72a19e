"""The ``oracle`` row and the headroom: how much better than the best heuristic a choice of
initial K and η per episode could do.

The oracle runs every episode under each setting of :data:`~adapark.bench.tuning.GRID` (the
adaptive planner with a shared initial K and η, 18 settings) and takes, per episode, the best
of those runs and of every heuristic row of the bench (static, dimension-aware, paper-adaptive,
tuned-eta, tuned-adaptive), chosen in hindsight: parked first, then the shortest time to park;
of the failures a timeout before a collision; ties to the first in that order. It is an upper
bound on what a one-decision-per-episode choice among those settings can reach, which no
policy can be expected to reach (it sees the outcome before it chooses); a per-step policy
(``eta``, ``delta_k``, ``steer``) may even pass it.

The headroom of a suite and vehicle class is the oracle's success rate less the best
heuristic's there.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from adapark.bench.planners import ORACLE, Planner
from adapark.bench.tuning import GRID, _label

#: Order of the outcomes when the oracle chooses (lower is better).
OUTCOME_RANK = {"parked": 0, "timeout": 1, "collision": 2}


def grid_planners() -> list[Planner]:
    """The settings of :data:`~adapark.bench.tuning.GRID` as heuristic planners."""
    return [
        Planner(f"grid {_label(s)}", "adaptive", s[3], initial_k=(s[0], s[1], s[2])) for s in GRID
    ]


def choose(
    runs: Sequence[tuple[Sequence[str], Sequence[dict[str, Any]]]],
) -> tuple[list[str], list[dict[str, Any]], list[int]]:
    """Per lane, the best of ``runs`` (outcomes and metrics of the same lanes under each
    setting): its outcome, its metrics and the index of the run chosen."""
    n = len(runs[0][0])
    outcomes, metrics, chosen = [], [], []
    for lane in range(n):

        def key(r: int, lane: int = lane) -> tuple[int, int, int]:
            o = runs[r][0][lane]
            steps = int(runs[r][1][lane]["steps"]) if o == "parked" else 0
            return (OUTCOME_RANK.get(o, 3), steps, r)

        best = min(range(len(runs)), key=key)
        outcomes.append(runs[best][0][lane])
        metrics.append(runs[best][1][lane])
        chosen.append(best)
    return outcomes, metrics, chosen


def describe(pool: Sequence[str]) -> dict[str, Any]:
    """The oracle's entry in the report's planners."""
    return {
        "name": ORACLE,
        "kind": "upper bound",
        "chooses_from": list(pool),
        "rule": "per episode, in hindsight: parked first, then the shortest time to park; "
        "a timeout before a collision; ties to the first listed",
        "note": "an upper bound that no policy can be expected to reach",
    }


def headroom(rows: Sequence[dict[str, Any]], heuristics: Sequence[str]) -> list[dict[str, Any]]:
    """Per suite and vehicle (preset, size class, ``all``) with an oracle row: the oracle's
    success rate, the best heuristic's, their difference, and the best learned planner's share
    of it."""
    index: dict[tuple[str, str], list[dict[str, Any]]] = {}
    for r in rows:
        index.setdefault((r["suite"], r["vehicle"]), []).append(r)
    out = []
    for (suite, vehicle), cell in index.items():
        oracle = next((r for r in cell if r["planner"] == ORACLE), None)
        heur = [r for r in cell if r["planner"] in heuristics]
        if oracle is None or not heur:
            continue
        best = max(heur, key=lambda r: r["parked"])
        learned = [r for r in cell if r["planner"] != ORACLE and r["planner"] not in heuristics]
        gap = oracle["parked"] - best["parked"]
        entry: dict[str, Any] = {
            "suite": suite,
            "vehicle": vehicle,
            "n": oracle["n"],
            "oracle": oracle["parked"],
            "best_heuristic": best["planner"],
            "best_heuristic_parked": best["parked"],
            "headroom": round(gap, 6),
            "best_learned": None,
            "best_learned_parked": None,
            "captured": None,
        }
        if learned:
            bl = max(learned, key=lambda r: r["parked"])
            entry["best_learned"] = bl["planner"]
            entry["best_learned_parked"] = bl["parked"]
            entry["captured"] = round((bl["parked"] - best["parked"]) / gap, 4) if gap > 0 else None
        out.append(entry)
    return out
