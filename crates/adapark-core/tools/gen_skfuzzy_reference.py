#!/usr/bin/env python3
"""Reference outputs of random Mamdani systems computed with scikit-fuzzy.

Writes tests/data/skfuzzy_reference.json, read by tests/fuzzy_skfuzzy.rs.

Run from the crate root (needs numpy and scikit-fuzzy, which needs scipy):

    python3 tools/gen_skfuzzy_reference.py

Each system has 1-4 inputs with 2-5 trimf/trapmf terms, a random rule table (a full table
with some rules dropped, or a sparse one with "don't care" antecedents and random weights) and
2-5 trimf/trapmf output terms. It is evaluated the plain scikit-fuzzy way:

* input degrees: skfuzzy.interp_membership on the term sampled over INPUT_RESOLUTION points,
  with zero_outside_x=False, i.e. numpy.interp clamping at the universe ends;
* rule strength: weight * min of the antecedent degrees (np.fmin), "don't care" skipped
  (scikit-fuzzy has no rule weights: the product is applied here, as the Rust engine does);
* implication min (np.fmin) and aggregation max (np.fmax) over the output universe sampled with
  OUTPUT_RESOLUTION points (numpy.linspace);
* skfuzzy.defuzz(y, aggregate, 'centroid'); where it raises EmptyMembershipError (no rule fired)
  the expected value is null.

Input term vertices inside the universe are snapped to the input grid, so interpolating the
sampled terms is exact and the comparison tests the inference, not scikit-fuzzy's sampling of
the inputs. Vertical input edges occur only at the universe ends for the same reason. Output
vertices are not snapped: the discretisation error of the sampled centroid is part of what the
test measures against the exact centroid.
"""

import json
import platform
import sys
from pathlib import Path

import numpy as np
import skfuzzy as fuzz
from skfuzzy.defuzzify.exceptions import EmptyMembershipError

SEED = 20_240_611
N_SYSTEMS = 30
N_POINTS = 20
INPUT_RESOLUTION = 1001
OUTPUT_RESOLUTION = 2001
COMMAND = "python3 tools/gen_skfuzzy_reference.py"
OUT_PATH = Path(__file__).resolve().parent.parent / "tests" / "data" / "skfuzzy_reference.json"

rng = np.random.default_rng(SEED)


def random_universe():
    """A finite universe with a random offset and scale."""
    span = 10.0 ** rng.uniform(-1.0, 2.5)
    lo = rng.uniform(-1.0, 1.0) * span
    return float(lo), float(lo + span)


def random_terms(universe, n, snap_grid=None):
    """n overlapping trimf/trapmf terms roughly partitioning the universe.

    With snap_grid, vertices inside the universe are moved to the nearest grid point and
    vertical edges are only allowed at the universe ends.
    """
    lo, hi = universe
    span = hi - lo
    step = span / (n - 1)
    centres = lo + step * (np.arange(n) + rng.uniform(-0.3, 0.3, n))
    centres[0] = lo + rng.uniform(-0.1, 0.2) * step
    centres[-1] = hi - rng.uniform(-0.1, 0.2) * step
    centres.sort()

    def snap(x):
        if snap_grid is None or not lo < x < hi:
            return float(x)
        return float(snap_grid[np.argmin(np.abs(snap_grid - x))])

    terms = []
    for i, c in enumerate(centres):
        left = c - step * rng.uniform(0.5, 1.5)
        right = c + step * rng.uniform(0.5, 1.5)
        trap = rng.random() < 0.5
        if trap:
            half = step * rng.uniform(0.0, 0.35)
            b, cc = c - half, c + half
        else:
            b = cc = c
        # Shoulders reaching past the universe ends, like trap(-R, 0, 0.75R, R).
        if i == 0 and rng.random() < 0.5:
            trap = True
            left, b = lo - step, lo if snap_grid is not None else lo - rng.uniform(0, 0.2) * step
        if i == n - 1 and rng.random() < 0.5:
            trap = True
            cc, right = (hi if snap_grid is not None else hi + rng.uniform(0, 0.2) * step), hi + step
        # Vertical edges: anywhere for outputs, at the universe ends only for inputs.
        if snap_grid is None:
            if rng.random() < 0.15:
                left = b
            if rng.random() < 0.15:
                right = cc
        else:
            if i == 0 and rng.random() < 0.2:
                left = b = lo
            if i == n - 1 and rng.random() < 0.2:
                cc = right = hi
        a, b, cc, d = sorted(snap(v) for v in (left, b, cc, right))
        if trap:
            mf = {"kind": "trapezoid", "a": a, "b": b, "c": cc, "d": d}
        else:
            mf = {"kind": "triangle", "a": a, "b": b, "c": d}
        terms.append({"name": f"t{i}", "mf": mf})
    return terms


def sample(mf, grid):
    """The membership function sampled with scikit-fuzzy's generators."""
    if mf["kind"] == "triangle":
        return fuzz.trimf(grid, [mf["a"], mf["b"], mf["c"]])
    return fuzz.trapmf(grid, [mf["a"], mf["b"], mf["c"], mf["d"]])


def random_rules(term_counts, n_out):
    """A full table with ~10% of rules dropped, or a sparse table with don't-cares."""
    weighted = rng.random() < 0.5

    def weight():
        if not weighted:
            return 1.0
        return 0.0 if rng.random() < 0.05 else float(rng.uniform(0.1, 1.0))

    rules = []
    total = int(np.prod(term_counts))
    if total <= 200 and rng.random() < 0.6:
        for combo in np.ndindex(*term_counts):
            if rng.random() < 0.1:
                continue
            rules.append(
                {
                    "antecedents": [int(t) for t in combo],
                    "consequent": int(rng.integers(n_out)),
                    "weight": weight(),
                }
            )
    else:
        for _ in range(int(rng.integers(1, 40))):
            antecedents = [
                None if rng.random() < 0.25 else int(rng.integers(n)) for n in term_counts
            ]
            rules.append(
                {
                    "antecedents": antecedents,
                    "consequent": int(rng.integers(n_out)),
                    "weight": weight(),
                }
            )
    if not rules:
        rules.append({"antecedents": [0] * len(term_counts), "consequent": 0, "weight": 1.0})
    return rules


def random_point(inputs):
    """Mostly inside the universes, sometimes beyond them or exactly on a vertex."""
    x = []
    for var in inputs:
        lo, hi = var["universe"]
        r = rng.random()
        if r < 0.1:
            x.append(float(lo - rng.uniform(0.0, 0.3) * (hi - lo)))
        elif r < 0.2:
            x.append(float(hi + rng.uniform(0.0, 0.3) * (hi - lo)))
        elif r < 0.3:
            mf = var["terms"][rng.integers(len(var["terms"]))]["mf"]
            v = float(mf[str(rng.choice([k for k in mf if k != "kind"]))])
            x.append(min(max(v, lo), hi))
        else:
            x.append(float(rng.uniform(lo, hi)))
    return x


def evaluate(system, x):
    """scikit-fuzzy evaluation; returns (centroid or None, max rule strength)."""
    degrees = []
    for var, xi in zip(system["inputs"], x):
        grid = np.linspace(*var["universe"], INPUT_RESOLUTION)
        degrees.append(
            [
                float(fuzz.interp_membership(grid, sample(t["mf"], grid), xi, zero_outside_x=False))
                for t in var["terms"]
            ]
        )
    y = np.linspace(*system["output"]["universe"], OUTPUT_RESOLUTION)
    out_mfs = [sample(t["mf"], y) for t in system["output"]["terms"]]
    aggregate = np.zeros_like(y)
    max_strength = 0.0
    for rule in system["rules"]:
        strength = 1.0
        for i, t in enumerate(rule["antecedents"]):
            if t is not None:
                strength = np.fmin(strength, degrees[i][t])
        strength = rule["weight"] * strength
        max_strength = max(max_strength, float(strength))
        aggregate = np.fmax(aggregate, np.fmin(strength, out_mfs[rule["consequent"]]))
    try:
        return float(fuzz.defuzz(y, aggregate, "centroid")), max_strength
    except EmptyMembershipError:
        return None, max_strength


def main():
    cases = []
    for case_id in range(N_SYSTEMS):
        n_inputs = int(rng.integers(1, 5))
        inputs = []
        for i in range(n_inputs):
            universe = random_universe()
            grid = np.linspace(*universe, INPUT_RESOLUTION)
            n_terms = int(rng.integers(2, 6))
            inputs.append(
                {
                    "name": f"x{i}",
                    "universe": list(universe),
                    "terms": random_terms(universe, n_terms, snap_grid=grid),
                }
            )
        out_universe = random_universe()
        output = {
            "name": "y",
            "universe": list(out_universe),
            "terms": random_terms(out_universe, int(rng.integers(2, 6))),
        }
        system = {
            "inputs": inputs,
            "output": output,
            "rules": random_rules([len(v["terms"]) for v in inputs], len(output["terms"])),
            "defuzzifier": {"kind": "centroid_discrete", "resolution": OUTPUT_RESOLUTION},
            "no_fire_output": 0.5 * (out_universe[0] + out_universe[1]),
        }
        evaluations = []
        for _ in range(N_POINTS):
            x = random_point(inputs)
            expected, max_strength = evaluate(system, x)
            evaluations.append({"x": x, "expected": expected, "max_strength": max_strength})
        cases.append({"id": case_id, "system": system, "evaluations": evaluations})

    doc = {
        "generator": "tools/gen_skfuzzy_reference.py",
        "command": COMMAND,
        "skfuzzy_version": fuzz.__version__,
        "numpy_version": np.__version__,
        "python_version": platform.python_version(),
        "seed": SEED,
        "input_resolution": INPUT_RESOLUTION,
        "output_resolution": OUTPUT_RESOLUTION,
        "rule_strength": "weight * min(antecedent degrees); implication min, aggregation max",
        "cases": cases,
    }
    OUT_PATH.parent.mkdir(parents=True, exist_ok=True)
    OUT_PATH.write_text(json.dumps(doc, indent=1) + "\n")
    n_eval = sum(len(c["evaluations"]) for c in cases)
    n_null = sum(e["expected"] is None for c in cases for e in c["evaluations"])
    print(f"wrote {OUT_PATH}: {len(cases)} systems, {n_eval} evaluations, {n_null} without firing",
          file=sys.stderr)


if __name__ == "__main__":
    main()
