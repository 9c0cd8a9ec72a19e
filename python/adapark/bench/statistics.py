"""Statistics of ``adapark bench``: rates with Wilson intervals, means per row."""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Any

import numpy as np

from adapark._adapark import OUTCOME_NAMES
from adapark.bench.episodes import METRIC_FIELDS

#: The outcomes of ended episodes, in the core's order (parked, collision, timeout).
OUTCOMES: tuple[str, ...] = tuple(name for name in OUTCOME_NAMES if name != "running")


def wilson(k: int, n: int, z: float = 1.959964) -> tuple[float, float]:
    """95 % Wilson score interval of a proportion k/n."""
    if n == 0:
        return (0.0, 0.0)
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return (0.0 if k == 0 else max(0.0, c - h), 1.0 if k == n else min(1.0, c + h))


def aggregate(episodes: Iterable[dict[str, Any]], dt_s: float) -> list[dict[str, Any]]:
    """Rows per suite × planner × vehicle (and "all" per suite × planner)."""
    buckets: dict[tuple[str, str, str], list[dict[str, Any]]] = {}
    for e in episodes:
        for vehicle in (e["vehicle"], "all"):
            buckets.setdefault((e["suite"], e["planner"], vehicle), []).append(e)
    rows = []
    for (suite, planner, vehicle), eps in buckets.items():
        n = len(eps)
        row: dict[str, Any] = {"suite": suite, "planner": planner, "vehicle": vehicle, "n": n}
        for outcome in OUTCOMES:
            k = sum(e["outcome"] == outcome for e in eps)
            lo, hi = wilson(k, n)
            row[outcome] = k / n
            row[f"{outcome}_ci95"] = [round(lo, 4), round(hi, 4)]
        parked = [e for e in eps if e["outcome"] == "parked"]
        row["time_to_park_s"] = (
            float(np.mean([e["steps"] for e in parked])) * dt_s if parked else None
        )
        for f in METRIC_FIELDS:
            pool = parked if f.startswith("final_") else eps
            row[f] = float(np.mean([e[f] for e in pool])) if pool else None
        rows.append(row)
    return rows
