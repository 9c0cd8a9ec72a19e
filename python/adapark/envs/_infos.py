"""The vector envs' infos: per-lane dicts batched as Gymnasium batches them, in one pass."""

from __future__ import annotations

from typing import Any

import numpy as np


def lane_mask(lanes: list[int], n: int) -> np.ndarray:
    """A bool mask of ``n`` lanes, True at ``lanes``."""
    mask = np.zeros(n, dtype=np.bool_)
    mask[lanes] = True
    return mask


def grouped_info(values: list[dict[str, Any]], lanes: list[int], n: int) -> dict[str, Any]:
    """The info dicts ``values[k]`` of lanes ``lanes[k]`` (increasing), all with the same keys,
    batched as Gymnasium's ``VectorEnv._add_info`` batches them lane by lane: per key an array
    of ``n`` entries typed after the first lane's value (an object array for other values,
    nested dicts batched alike) and its ``_key`` mask. One pass per key instead of one per lane
    and key, which costs about 0.1 s when a thousand lanes end at once.
    """
    out: dict[str, Any] = {}
    for key in values[0]:
        column = [v[key] for v in values]
        first = column[0]
        array: Any
        if isinstance(first, dict):
            array = grouped_info(column, lanes, n)
        elif type(first) in (int, float, bool) or issubclass(type(first), np.number):
            array = np.zeros(n, dtype=type(first))
            array[lanes] = column
        elif isinstance(first, np.ndarray):
            array = np.zeros((n, *first.shape), dtype=first.dtype)
            array[lanes] = column
        else:
            array = np.full(n, None, dtype=object)
            for lane, value in zip(lanes, column, strict=True):
                array[lane] = value
        out[key] = array
        out[f"_{key}"] = lane_mask(lanes, n)
    return out
