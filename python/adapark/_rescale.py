"""Actions in [-1, 1] mapped onto an action box: the one rescale of training and inference.

Agents act in [-1, 1] (PPO's Gaussian and SAC's tanh both want it); ``UnitActionVecEnv`` maps
their actions onto the env's box in training and ``LearnedPolicy.predict`` does the same at
inference, through :func:`from_unit`, so that the two cannot drift apart.
"""

from __future__ import annotations

from typing import Any

import numpy as np


def from_unit(actions: Any, low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """``actions`` clipped into [-1, 1] and mapped affinely onto ``[low, high]`` (float32 when
    ``low`` and ``high`` are): -1 gives ``low``, 1 gives ``high``."""
    a = np.clip(np.asarray(actions, dtype=np.float32), -1.0, 1.0)
    return low + (a + 1.0) * 0.5 * (high - low)
