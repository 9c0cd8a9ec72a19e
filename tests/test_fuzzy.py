"""The Rust fuzzy engine against scikit-fuzzy on random systems."""

import pickle

import numpy as np
import pytest
import skfuzzy as fuzz
from adapark import InvalidActionError, InvalidConfigError, fuzzy


def random_terms(rng, lo, hi, count):
    """Triangles and trapezoids covering [lo, hi]."""
    centres = np.linspace(lo, hi, count)
    step = (hi - lo) / (count - 1)
    terms = {}
    for i, c in enumerate(centres):
        w = step * rng.uniform(0.8, 1.6)
        if rng.random() < 0.5:
            terms[f"t{i}"] = fuzzy.triangle(c - w, c + rng.uniform(-0.2, 0.2) * step, c + w)
        else:
            b = c - rng.uniform(0.05, 0.3) * step
            terms[f"t{i}"] = fuzzy.trapezoid(c - w, b, c + rng.uniform(0.05, 0.3) * step, c + w)
    return terms


def sk_degree(mf, x):
    if mf["kind"] == "triangle":
        return float(fuzz.trimf(np.array([x]), [mf["a"], mf["b"], mf["c"]])[0])
    return float(fuzz.trapmf(np.array([x]), [mf["a"], mf["b"], mf["c"], mf["d"]])[0])


def sk_curve(mf, y):
    if mf["kind"] == "triangle":
        return fuzz.trimf(y, [mf["a"], mf["b"], mf["c"]])
    return fuzz.trapmf(y, [mf["a"], mf["b"], mf["c"], mf["d"]])


def random_system(seed, defuzzifier, resolution):
    rng = np.random.default_rng(seed)
    n_inputs = int(rng.integers(1, 4))
    inputs = [
        fuzzy.variable(f"x{i}", (0.0, 10.0), random_terms(rng, 0.0, 10.0, int(rng.integers(2, 5))))
        for i in range(n_inputs)
    ]
    output = fuzzy.variable("y", (-5.0, 5.0), random_terms(rng, -5.0, 5.0, 4))
    rules = []
    for _ in range(int(rng.integers(3, 9))):
        ante = {
            v["name"]: v["terms"][int(rng.integers(len(v["terms"])))]["name"]
            for v in inputs
            if rng.random() < 0.8
        }
        rules.append((ante, f"t{int(rng.integers(4))}", float(rng.uniform(0.5, 1.0))))
    return fuzzy.FuzzySystem(inputs, output, rules, defuzzifier, resolution, no_fire_output=0.0)


def sk_evaluate(system, x, resolution):
    """Mamdani with scikit-fuzzy's primitives: min AND, min implication, max aggregation."""
    spec = system.spec
    y = np.linspace(*spec["output"]["universe"], resolution)
    aggregate = np.zeros_like(y)
    for rule in spec["rules"]:
        s = 1.0
        for var, term, xi in zip(spec["inputs"], rule["antecedents"], x, strict=True):
            if term is not None:
                lo, hi = var["universe"]
                s = min(s, sk_degree(var["terms"][term]["mf"], float(np.clip(xi, lo, hi))))
        s *= rule["weight"]
        curve = sk_curve(spec["output"]["terms"][rule["consequent"]]["mf"], y)
        aggregate = np.fmax(aggregate, np.fmin(s, curve))
    if aggregate.sum() == 0:
        return None
    return fuzz.defuzz(y, aggregate, "centroid")


@pytest.mark.parametrize("seed", range(8))
def test_centroid_matches_scikit_fuzzy(seed):
    resolution = 1001
    system = random_system(seed, "centroid_discrete", resolution)
    exact = fuzzy.FuzzySystem.from_spec({**system.spec, "defuzzifier": {"kind": "centroid_exact"}})
    rng = np.random.default_rng(100 + seed)
    checked = 0
    for _ in range(25):
        x = rng.uniform(-1.0, 11.0, len(system.input_names))
        ref = sk_evaluate(system, x, resolution)
        out, fired, _ = system.evaluate_detailed(*x)
        if ref is None:
            assert not fired and out == 0.0
            continue
        checked += 1
        assert fired
        assert out == pytest.approx(ref, abs=1e-9)
        # The exact centroid is the limit of the sampled one.
        assert exact.evaluate(*x) == pytest.approx(sk_evaluate(system, x, 20001), abs=2e-3)
    assert checked > 0


def test_memberships_match_scikit_fuzzy():
    x = np.linspace(-2, 12, 301)
    for mf, ref in [
        (fuzzy.triangle(1, 4, 6), fuzz.trimf(x, [1, 4, 6])),
        (fuzzy.trapezoid(0, 2, 5, 9), fuzz.trapmf(x, [0, 2, 5, 9])),
        (fuzzy.gaussian(3, 1.5), fuzz.gaussmf(x, 3, 1.5)),
        (fuzzy.bell(2, 3, 5), fuzz.gbellmf(x, 2, 3, 5)),
        (fuzzy.sigmoid(1.7, 4), fuzz.sigmf(x, 4, 1.7)),
    ]:
        assert np.allclose(fuzzy.degrees(mf, x), ref, atol=1e-12), mf["kind"]


def test_named_inputs_many_and_pickle():
    system = random_system(3, "centroid_exact", None)
    x = np.random.default_rng(0).uniform(0, 10, (50, len(system.input_names)))
    many = system.evaluate_many(x)
    single = [system.evaluate(*row) for row in x]
    assert np.array_equal(many, single)
    named = dict(zip(system.input_names, x[0], strict=True))
    assert system.evaluate(**named) == single[0]
    twin = pickle.loads(pickle.dumps(system.native))
    assert twin.evaluate(list(x[1]))[0] == single[1]


def test_errors():
    v = fuzzy.variable("x", (0, 1), {"lo": fuzzy.triangle(-1, 0, 1)})
    with pytest.raises(InvalidConfigError, match="no term"):
        fuzzy.FuzzySystem([v], v, [({"x": "hi"}, "lo")])
    with pytest.raises(InvalidConfigError, match="universe"):
        bad = fuzzy.variable("x", (1, 0), {"lo": fuzzy.triangle(-1, 0, 1)})
        fuzzy.FuzzySystem([bad], v, [({"x": "lo"}, "lo")])
    with pytest.raises(InvalidConfigError):
        fuzzy.FuzzySystem([v], v, [({"x": "lo"}, "lo")], defuzzifier="median")
    system = fuzzy.FuzzySystem([v], v, [({"x": "lo"}, "lo")])
    with pytest.raises(InvalidActionError, match="NaN"):
        system.evaluate(float("nan"))
    with pytest.raises(InvalidActionError, match="expected 1"):
        system.evaluate(0.1, 0.2)
    with pytest.raises(InvalidConfigError):
        fuzzy.degrees(fuzzy.triangle(3, 2, 1), [0.5])
