"""Random vehicle sizes: the one sampler of the bench's random suites and of training's
``vehicles = {"length_m": ..., "width_m": ..., "count": n}``."""

from __future__ import annotations

import numpy as np


def random_sizes(
    n: int, ranges: tuple[tuple[float, float], tuple[float, float]], seed: int
) -> list[tuple[float, float]]:
    """``n`` (L, W) pairs drawn uniformly from ``ranges`` (``(L range, W range)``, metres),
    rounded to millimetres; L then W of each pair in turn from one generator seeded ``seed``."""
    rng = np.random.default_rng(seed)
    (l_lo, l_hi), (w_lo, w_hi) = ranges
    return [
        (round(float(rng.uniform(l_lo, l_hi)), 3), round(float(rng.uniform(w_lo, w_hi)), 3))
        for _ in range(n)
    ]
