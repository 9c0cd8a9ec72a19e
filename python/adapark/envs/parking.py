"""``adapark/Parking-v0``: per-step control of the planner's adaptation, or of the car."""

from __future__ import annotations

from typing import Any

import numpy as np

from adapark import _adapark, _config
from adapark._adapark import InvalidConfigError
from adapark.envs._base import NativeEnv

#: The action modes of ``Parking-v0`` (``initial_k`` is ``InitialK-v0``'s).
ACTION_MODES = tuple(
    name for name, mode in _adapark.ACTION_MODES.items() if mode["agent"] and name != "initial_k"
)


def action_bounds(action_mode: str, eta_max: float) -> tuple[np.ndarray, np.ndarray]:
    """Bounds of the actions of ``Parking-v0`` in ``action_mode``."""
    if action_mode not in ACTION_MODES:
        raise InvalidConfigError(f"action_mode must be one of {ACTION_MODES}, got {action_mode!r}")
    mode = _adapark.ACTION_MODES[action_mode]
    low, high = np.asarray(mode["low"]), np.asarray(mode["high"])
    if action_mode == "eta":
        if not (np.isfinite(eta_max) and 0.0 < eta_max <= 10.0):
            raise InvalidConfigError(f"eta_max must be in (0, 10], got {eta_max!r}")
        high = np.full(mode["dim"], eta_max)
    return low, high


class ParkingEnv(NativeEnv):
    r"""
    ## Description

    Parallel parking with obstacle avoidance, simulated in Rust: a car-like vehicle with twelve
    ultrasonic sensors drives along a road and parks in a slot at its right, avoiding walls,
    parked cars and obstacles that appear or move. The hybrid fuzzy planner of Nakrani & Joshi
    (2021) drives (a parking controller, a fuzzy obstacle-avoidance controller and the decision
    module between them); its membership functions are scaled by the adaptive dimension factors
    K1, K2, K3 of the left, front and right sensor groups. The agent controls that adaptation
    (``action_mode="eta"`` or ``"delta_k"``) or the car itself (``"steer"``).

    ## Action Space

    ``Box(float32)``; values outside the bounds are clipped (however large), NaN, infinity, a
    wrong shape or a dtype that is not real numbers (complex, strings, bools, objects) raise
    ``adapark.InvalidActionError``. Calls from a second thread while one is running, and calls
    after ``close()``, raise ``adapark.CallOrderError`` (see ``docs/robustness.md``).

    | action_mode | shape | bounds | meaning |
    |-------------|-------|--------|---------|
    | ``"eta"`` (default) | (3,) | [0, ``eta_max``] m² | η1..η3 of eq. (12) for this step; 0 means no adaptation |
    | ``"delta_k"`` | (3,) | [-0.05, 0.05] | ΔK1..ΔK3 added this step (eq. (12) bypassed; Ki stays within eq. (8)) |
    | ``"steer"`` | (2,) | [-1, 1] | steering as a fraction of full lock (positive left), speed as a fraction of the cruise speed (negative reverses) |

    ``eta_max`` defaults to five times ``adapark.DEFAULT_ETA`` (the η of the paper's planner as
    this project calibrated it). With η = ``DEFAULT_ETA`` every step this env *is* the paper's
    adaptive planner; with η = 0 it is the dimension-aware planner. Adaptation only acts when
    ``planner="adaptive"`` (the default); ``"dimension-aware"`` and ``"static"`` keep Ki = 1, and
    ``"static"`` also fixes the memberships at the values of the Hyundai i20 (the paper's Fig. 5
    baseline), so the baselines in ``adapark.baselines`` compare faithfully.

    ## Observation Space

    ``Box(float32, shape=(26,))``, names in ``adapark.OBS_NAMES``:

    | index | name | unit | bounds |
    |-------|------|------|--------|
    | 0-2 | d1, d2, d3: left, front, right group distances (eq. (1)), frame of travel | m | [0, sensor range = 5] |
    | 3-14 | S1..S12 raw readings | m | [0, sensor range = 5] |
    | 15-17 | K1, K2, K3 | 1 | [0, 20] (eq. (8) keeps them within [W/2L, L/W]) |
    | 18 | distance from the body centre to the goal | m | [0, world diagonal] |
    | 19 | bearing of the goal in the frame of travel | rad | [-π, π] |
    | 20 | heading error to the goal heading | rad | [-π, π] |
    | 21 | signed speed | m/s | [-10, 10] |
    | 22 | gear: +1 forward, -1 reverse parking | 1 | [-1, 1] |
    | 23 | vehicle length L | m | [0.3, 20] |
    | 24 | vehicle width W | m | [0.3, 4] |
    | 25 | planner mode: 0 parking, 1 avoiding | 1 | [0, 1] |

    ## Rewards

    Per control tick, summed over the ticks of a step (``info["reward_terms"]`` holds the
    terms). ``reward=`` picks the weights: a preset of ``adapark.REWARD_PRESETS`` or a dict of
    weights by term (terms left out weigh 0; every weight finite and ≥ 0).

    | term | per tick | ``"shaped"`` (default) | ``"success"`` |
    |------|----------|------------------------|---------------|
    | ``progress`` | + w · metres gained towards the goal | 1 | 0 |
    | ``clearance`` | − w · Σi max(0, dis − di)/dis below d1s = d3s = 0.5 m, d2s = 1 m | 0.1 | 0 |
    | ``time`` | − w | 0.01 | 0 |
    | ``success`` | + w on the tick the car is parked | 10 | 1 |
    | ``collision`` | − w on the tick of a collision | 10 | 0 |

    Scale of ``"shaped"``, measured over 512 episodes of the paper's adaptive planner on the
    ``"random"`` generator with random presets: progress sums to 1-15 per episode (median
    13.7: the start's goal distance minus the end's), clearance to 0 down to −32 (median −12;
    at most 0.3 per tick), time to −0.15 down to −18.5 (a 2400-tick timeout costs 24). So its
    return is not ordered like the parked rate: 16 % of those parked episodes returned less
    than the best episode that did not park. ``"success"``'s episode return is 1 when the
    episode parks and 0 otherwise, so the mean return of a set of episodes *is* their parked
    rate (undiscounted). Collisions are deliberately worth 0 there: any collision penalty lets
    a policy that parks less but crashes less have the higher return. ``"shaped"`` stays the
    default here: with up to 2400 ticks per episode its dense terms give per-step credit, and
    the shipped models were trained on it.
    Weights can also come from ``config={"reward": {...}}`` (over the shaped defaults), but not
    together with ``reward=``.

    ## Starting State

    The scenario's start pose (turned round when ``reverse=True``), at rest, Ki at the planner's
    initial values (1). Sensor noise and dropout, a ``"random"`` vehicle and generated scenarios
    are drawn from the seed given to ``reset``.

    ## Episode End

    - Termination: the car is parked (footprint inside the slot, aligned within 5°, stopped) or
      it touched a wall or an obstacle.
    - Truncation: the episode's ``max_ticks`` (2400 ticks of 0.05 s by default) elapse, or the
      parking manoeuvre has nothing more to try and the car is not parked (outcome
      ``"timeout"``, ``metrics["failure_cause"]`` ``"no_plan"``, ``"blocked"`` or ``"stalled"``).
      The registration's ``max_episode_steps`` is 2400.

    ``info`` holds ``reward_terms`` and ``outcome`` (``"running"``, ``"parked"``, ``"collision"``,
    ``"timeout"``) at every step, and the core's ``metrics`` and ``is_success`` (parked) at the
    end: among the metrics ``gear_changes`` (direction changes of the car, each stop between a
    forward and a reverse move), ``time_to_park_s`` (seconds from the start to the parked
    stop, ``None`` unless parked), ``plans`` (plans the parking manoeuvre made), ``handover_s``
    (when the approach handed over to the manoeuvre, ``None`` if it never did), and
    ``failure_phase`` (``"approach"`` or ``"manoeuvre"``) and ``failure_cause`` (``"obstacle"``,
    ``"parked_car"``, ``"moving_obstacle"``, ``"wall"``, ``"kerb"``, ``"no_plan"``,
    ``"blocked"``, ``"stalled"`` or ``"timeout"``), both ``None`` when parked.

    ## Arguments

    ```python
    import gymnasium as gym
    import adapark

    env = gym.make("adapark/Parking-v0", action_mode="eta", scenario="paper-static",
                   vehicle="range-rover")
    ```

    - ``action_mode``: ``"eta"``, ``"delta_k"`` or ``"steer"``.
    - ``scenario``: an embedded name (``adapark.scenario_names()``), a path to a scenario JSON
      file, a scenario dict, a ``GeneratorConfig`` dict, or ``"random"`` (a generated scenario per
      episode, drawn from the seed).
    - ``vehicle``: a preset name (``adapark.vehicle_presets()``), ``(L, W)`` in metres (other
      dimensions from the nearest preset), a dict of vehicle fields (``width_m`` and
      ``length_m``, or the wheelbase and both overhangs, required; ``name``,
      ``wheelbase_m``, ``rear_overhang_m``, ``front_overhang_m``, ``max_steer_rad``,
      ``max_steer_rate_rad_s``, ``cruise_speed_m_s`` optional, the others from the nearest
      preset), ``"random"`` (uniform over the presets at each reset) or a list to sample from
      uniformly.
    - ``reverse``: reverse parking (rear sensors leading).
    - ``sensor_noise``: standard deviation of the range noise, metres.
    - ``ticks_per_step``: control ticks of 0.05 s per step (default 1).
    - ``planner``: ``"adaptive"`` (default), ``"dimension-aware"`` or ``"static"``.
    - ``eta_max``: upper bound of the ``"eta"`` actions, m².
    - ``reward``: ``"shaped"`` (default), ``"success"`` or a dict of weights (see Rewards).
    - ``config``: overrides of the core's episode configuration (``dt_s``, ``max_ticks``,
      ``sensors``, ``planner``, ``reward``...). The parking controller is the planned
      manoeuvre, the only one (``docs/parking.md``): ``planner.parking`` is accepted as
      ``"planned"`` for configs written before v0.2.0, and ``"reactive"`` (the controller
      removed in v0.2.0) raises ``InvalidConfigError``.
    - ``render_mode``: ``None``, ``"rgb_array"`` (a top-down uint8 frame drawn in Rust) or
      ``"human"`` (that frame in a matplotlib window).

    ## Vectorized environment

    ``gymnasium.make_vec("adapark/Parking-v0", num_envs=N, ...)`` returns
    ``adapark.ParkingVectorEnv``: all N lanes stepped by one Rust call with the GIL released
    (on every core from 64 lanes), ``autoreset_mode`` ``"NextStep"`` (default), ``"SameStep"``
    or ``"Disabled"``; ``reset(seed=s)`` seeds lane i with s + i, so lane i runs the episodes of
    this env seeded s + i bit for bit. ``adapark.sb3.ParkingVecEnv`` is the same batch as a
    stable-baselines3 ``VecEnv``.

    ## Version History

    - v0: initial version; ``reward=`` and ``info["is_success"]`` added later (the default
      reward unchanged).
    """

    def __init__(
        self,
        action_mode: str = "eta",
        *,
        eta_max: float = _config.DEFAULT_ETA_MAX,
        **kwargs: Any,
    ) -> None:
        low, high = action_bounds(action_mode, eta_max)
        self.action_mode = action_mode
        super().__init__(action_mode=action_mode, action_low=low, action_high=high, **kwargs)

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        return self._step_native(action)
