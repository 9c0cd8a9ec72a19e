"""The Rust Mamdani engine from Python: memberships, variables, rules, evaluation.

Inference is min AND, min implication, max aggregation, then a defuzzifier; inputs are clamped
to their universes (scikit-fuzzy's conventions, so results can be checked against it)::

    from adapark import fuzzy

    near_far = {"near": fuzzy.triangle(-1, 0, 1), "far": fuzzy.triangle(0, 1, 2)}
    system = fuzzy.FuzzySystem(
        inputs=[fuzzy.variable("distance", (0, 1), near_far)],
        output=fuzzy.variable("speed", (0, 1), {"slow": fuzzy.triangle(-1, 0, 1),
                                                "fast": fuzzy.triangle(0, 1, 2)}),
        rules=[({"distance": "near"}, "slow"), ({"distance": "far"}, "fast")],
    )
    system.evaluate(0.25)
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from adapark._adapark import InvalidConfigError, MamdaniSystem, membership_degrees

__all__ = [
    "FuzzySystem",
    "MamdaniSystem",
    "bell",
    "degrees",
    "gaussian",
    "sigmoid",
    "trapezoid",
    "triangle",
    "variable",
]


def triangle(a: float, b: float, c: float) -> dict[str, Any]:
    """0 at ``a``, 1 at ``b``, 0 at ``c`` (scikit-fuzzy's ``trimf``)."""
    return {"kind": "triangle", "a": float(a), "b": float(b), "c": float(c)}


def trapezoid(a: float, b: float, c: float, d: float) -> dict[str, Any]:
    """0 at ``a``, 1 from ``b`` to ``c``, 0 at ``d`` (scikit-fuzzy's ``trapmf``)."""
    return {"kind": "trapezoid", "a": float(a), "b": float(b), "c": float(c), "d": float(d)}


def gaussian(mean: float, sigma: float) -> dict[str, Any]:
    """``exp(-(x - mean)² / (2 sigma²))`` (scikit-fuzzy's ``gaussmf``)."""
    return {"kind": "gaussian", "mean": float(mean), "sigma": float(sigma)}


def bell(a: float, b: float, c: float) -> dict[str, Any]:
    """``1 / (1 + |(x - c) / a|^(2b))`` (scikit-fuzzy's ``gbellmf``)."""
    return {"kind": "generalized_bell", "a": float(a), "b": float(b), "c": float(c)}


def sigmoid(gain: float, center: float) -> dict[str, Any]:
    """``1 / (1 + exp(-gain (x - center)))`` (scikit-fuzzy's ``sigmf(x, center, gain)``)."""
    return {"kind": "sigmoid", "gain": float(gain), "center": float(center)}


def variable(
    name: str, universe: tuple[float, float], terms: Mapping[str, Mapping[str, Any]]
) -> dict[str, Any]:
    """A linguistic variable: a universe ``(lo, hi)`` and named terms (in order)."""
    return {
        "name": name,
        "universe": [float(universe[0]), float(universe[1])],
        "terms": [{"name": t, "mf": dict(mf)} for t, mf in terms.items()],
    }


def degrees(mf: Mapping[str, Any], x: Any) -> np.ndarray:
    """Degrees of one membership function at each of ``x``, computed in Rust."""
    return membership_degrees(json.dumps(dict(mf)), np.asarray(x, dtype=np.float64).ravel())


def _defuzzifier(kind: str, resolution: int | None) -> dict[str, Any]:
    if kind == "centroid_exact":
        return {"kind": kind}
    if kind in ("centroid_discrete", "bisector", "mean_of_maximum"):
        return {"kind": kind, "resolution": int(resolution if resolution is not None else 1001)}
    raise InvalidConfigError(
        'defuzzifier must be "centroid_exact", "centroid_discrete", "bisector" or '
        f'"mean_of_maximum", got {kind!r}'
    )


RuleLike = tuple[Mapping[str, str], str] | tuple[Mapping[str, str], str, float] | Mapping[str, Any]


class FuzzySystem:
    """A Mamdani system with named terms; evaluation runs in Rust.

    ``rules`` are ``(antecedents, consequent[, weight])`` with ``antecedents`` mapping input
    names to term names (inputs left out do not matter) and ``consequent`` an output term
    name, or dicts of the engine's own form (``{"antecedents": [0, None], "consequent": 1}``).
    """

    def __init__(
        self,
        inputs: Sequence[Mapping[str, Any]],
        output: Mapping[str, Any],
        rules: Sequence[RuleLike],
        defuzzifier: str = "centroid_exact",
        resolution: int | None = None,
        no_fire_output: float = 0.0,
    ) -> None:
        self.spec: dict[str, Any] = {
            "inputs": [dict(v) for v in inputs],
            "output": dict(output),
            "rules": [self._rule(r, inputs, output) for r in rules],
            "defuzzifier": _defuzzifier(defuzzifier, resolution),
            "no_fire_output": float(no_fire_output),
        }
        self.native = MamdaniSystem(json.dumps(self.spec))
        self.input_names = [v["name"] for v in inputs]

    @classmethod
    def from_spec(cls, spec: Mapping[str, Any]) -> FuzzySystem:
        """A system from the engine's serde form (as in :attr:`spec`)."""
        d = spec.get("defuzzifier", {"kind": "centroid_exact"})
        return cls(
            spec["inputs"],
            spec["output"],
            spec["rules"],
            defuzzifier=d["kind"],
            resolution=d.get("resolution"),
            no_fire_output=spec["no_fire_output"],
        )

    @staticmethod
    def _rule(
        rule: RuleLike, inputs: Sequence[Mapping[str, Any]], output: Mapping[str, Any]
    ) -> dict[str, Any]:
        if isinstance(rule, Mapping):
            return dict(rule)
        antecedents, consequent, *rest = rule
        names = [v["name"] for v in inputs]
        unknown = set(antecedents) - set(names)
        if unknown:
            raise InvalidConfigError(f"rule names unknown inputs {sorted(unknown)}")

        def index(var: Mapping[str, Any], term: str) -> int:
            terms = [t["name"] for t in var["terms"]]
            if term not in terms:
                raise InvalidConfigError(f"variable {var['name']!r} has no term {term!r}")
            return terms.index(term)

        return {
            "antecedents": [
                index(v, antecedents[v["name"]]) if v["name"] in antecedents else None
                for v in inputs
            ],
            "consequent": index(output, consequent),
            "weight": float(rest[0]) if rest else 1.0,
        }

    def evaluate(self, *values: float, **named: float) -> float:
        """The crisp output for one value per input (positional, or by input name)."""
        return self.evaluate_detailed(*values, **named)[0]

    def evaluate_detailed(self, *values: float, **named: float) -> tuple[float, bool, float]:
        """Crisp output, whether a rule fired, and the largest firing strength."""
        if named:
            if values:
                raise InvalidConfigError("give input values by position or by name, not both")
            missing = [n for n in self.input_names if n not in named]
            if missing:
                raise InvalidConfigError(f"missing input values for {missing}")
            values = tuple(named[n] for n in self.input_names)
        return self.native.evaluate([float(v) for v in values])

    def evaluate_many(self, values: Any) -> np.ndarray:
        """Crisp outputs for rows of input values (n × inputs)."""
        return self.native.evaluate_many(
            np.atleast_2d(np.ascontiguousarray(values, dtype=np.float64))
        )
