"""``adapark/InitialK-v0``: one decision per episode, the initial Ki and η."""

from __future__ import annotations

from typing import Any

import numpy as np

from adapark import _adapark, _config
from adapark._adapark import InvalidConfigError
from adapark.envs._base import NativeEnv


def action_bounds(eta_max: float, kwargs: dict[str, Any]) -> tuple[np.ndarray, np.ndarray]:
    """Bounds of the actions of ``InitialK-v0``; rejects the keywords it does not take."""
    if not (np.isfinite(eta_max) and 0.0 < eta_max <= 10.0):
        raise InvalidConfigError(f"eta_max must be in (0, 10], got {eta_max!r}")
    for key in ("action_mode", "ticks_per_step"):
        if key in kwargs:
            raise InvalidConfigError(f"InitialK-v0 does not take {key}")
    mode = _adapark.ACTION_MODES["initial_k"]
    k_hi = mode["high"][:3]
    return np.array(mode["low"]), np.array(k_hi + [eta_max] * 3)


class InitialKEnv(NativeEnv):
    r"""
    ## Description

    The same parking world as ``adapark/Parking-v0``, with one decision per episode: the agent
    picks the adaptive planner's initial dimension factors K1..K3 and its learning rates
    η1..η3; the fuzzy planner then drives the whole episode inside one ``step``, in Rust, with
    no Python per tick. A contextual bandit: the observation tells the vehicle (L, W), the
    scenario's first readings and the gear.

    ## Action Space

    ``Box(float32, shape=(6,))``: ``[K1, K2, K3, η1, η2, η3]``, Ki in [0.2, 3.0] (then clamped
    per vehicle into eq. (8), [W/2L, L/W]) and ηi in [0, ``eta_max``] m². Values outside are
    clipped; NaN, infinity, a wrong shape or a non-real dtype raise
    ``adapark.InvalidActionError``. Only the
    ``"adaptive"`` planner uses them (the other variants fix Ki = 1 and η = 0).

    ## Observation Space

    The 26 values of ``Parking-v0`` (see its table and ``adapark.OBS_NAMES``) at the start of
    the episode after ``reset``, at its end after ``step``.

    ## Rewards

    The episode's reward of ``Parking-v0`` summed over all its ticks, with the weights of
    ``reward=`` (``info["reward_terms"]`` holds the sums per term; see ``Parking-v0`` for the
    terms). The default, ``"success"``, is 1 when the episode parked and 0 after a collision or
    a timeout: the bandit's expected reward is the parked rate of its choice, and the mean
    return of an evaluation is its success rate. ``reward="shaped"`` gives the shaped return
    (progress, clearance and time terms, +10 parked, −10 collision; what the shipped
    ``learned-initial-k`` model was trained on), whose order is not the parked rate's.

    ## Starting State

    As ``Parking-v0``.

    ## Episode End

    Every episode is one step: terminated when it ended parked or in a collision, truncated on
    a timeout. ``info`` holds ``reward_terms``, ``outcome``, ``is_success`` (parked) and the
    core's ``metrics`` (with ``gear_changes`` and ``time_to_park_s``, as in
    ``adapark/Parking-v0``).

    ## Arguments

    ```python
    import gymnasium as gym
    import adapark

    env = gym.make("adapark/InitialK-v0", scenario="paper-narrow", vehicle="random")
    ```

    The keywords of ``Parking-v0`` except ``action_mode`` and ``ticks_per_step``: ``scenario``,
    ``vehicle``, ``reverse``, ``sensor_noise``, ``planner``, ``eta_max``, ``reward``
    (``"success"`` by default here), ``config``, ``render_mode`` (the frame after the step
    shows the whole path).

    ## Vectorized environment

    ``gymnasium.make_vec("adapark/InitialK-v0", num_envs=N)`` returns
    ``adapark.InitialKVectorEnv``: each step runs all N episodes to their ends in one Rust call
    (GIL released, on every core from 64 lanes). Prefer ``autoreset_mode="SameStep"``: under
    Gymnasium's default ``"NextStep"`` every other step only resets the lanes.

    ## Version History

    - v0: initial version; the default reward became ``"success"`` (it was the shaped
      return) and ``info["is_success"]`` was added.
    """

    def __init__(self, *, eta_max: float = _config.DEFAULT_ETA_MAX, **kwargs: Any) -> None:
        low, high = action_bounds(eta_max, kwargs)
        super().__init__(action_mode="initial_k", action_low=low, action_high=high, **kwargs)

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        return self._step_native(action)
