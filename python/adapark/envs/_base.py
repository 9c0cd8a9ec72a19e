"""What the single environments share: keywords, the native batch of one, rendering."""

from __future__ import annotations

import json
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np

from adapark import _adapark, _config
from adapark._adapark import CallOrderError, InvalidActionError, InvalidConfigError, NativeBatch
from adapark._guard import ExclusiveGuard

REWARD_TERM_NAMES: tuple[str, ...] = tuple(_adapark.REWARD_TERM_NAMES)
OUTCOME_NAMES: tuple[str, ...] = tuple(_adapark.OUTCOME_NAMES)


@dataclass(frozen=True)
class NativeSpec:
    """The environments' keywords resolved: what a native batch of any size is built from.

    The single envs, the vector envs and the stable-baselines3 VecEnv all build their batches
    and spaces from one of these, so that they simulate the same episodes.
    """

    action_mode: str
    action_low: np.ndarray
    action_high: np.ndarray
    scenario: _config.ScenarioArg
    vehicle: _config.VehicleArg
    episode_config: dict[str, Any]
    ticks_per_step: int
    observation_space: gym.spaces.Box
    action_space: gym.spaces.Box
    render_fps: int
    #: Vehicle sets already found to fit the scenario (see ``check_fits``).
    _fitting: set[_config.VehicleArg] = field(default_factory=set, compare=False, repr=False)

    def batch(self, num_lanes: int) -> NativeBatch:
        """A native batch of ``num_lanes`` lanes (not reset yet).

        Raises ``InvalidScenarioError`` naming the vehicle and the scenario when a vehicle the
        batch may draw (any of a list or ``"random"``) cannot start in the scenario.
        """
        batch = NativeBatch(
            int(num_lanes),
            scenario=self.scenario.scenario,
            vehicle=self.vehicle.first,
            config_json=json.dumps(self.episode_config),
            action_mode=self.action_mode,
            action_low=[float(v) for v in self.action_low],
            action_high=[float(v) for v in self.action_high],
            ticks_per_step=self.ticks_per_step,
            generator=self.scenario.generator,
        )
        # The constructor checked the first vehicle; a list must fit whole, not fail at the
        # reset that happens to draw a car too big for the scenario.
        self.check_fits(batch, self.vehicle)
        return batch

    def check_fits(self, batch: NativeBatch, vehicles: _config.VehicleArg) -> None:
        """Fails unless every vehicle of ``vehicles`` can start in the scenario of ``batch``
        (an ``InvalidScenarioError`` naming the vehicle and the scenario)."""
        if vehicles in self._fitting:
            return
        batch.check_vehicles(list(vehicles.choices))
        if len(self._fitting) >= 256:  # a bound, for callers that pass new vehicles each reset
            self._fitting.clear()
        self._fitting.add(vehicles)


def native_spec(
    *,
    action_mode: str,
    action_low: np.ndarray,
    action_high: np.ndarray,
    scenario: Any = "paper-static",
    vehicle: Any = "i20",
    reverse: bool = False,
    sensor_noise: float = 0.0,
    ticks_per_step: int = 1,
    planner: str = "adaptive",
    config: dict[str, Any] | None = None,
    reward: Any = None,
    record_trace: bool = False,
) -> NativeSpec:
    """Resolves the keywords shared by every environment (see ``ParkingEnv``)."""
    scenario_arg = _config.resolve_scenario(scenario)
    vehicle_arg = _config.resolve_vehicle(vehicle)
    episode_config = _config.episode_config(
        planner=planner,
        reverse=reverse,
        sensor_noise=sensor_noise,
        record_trace=record_trace,
        config=config,
        reward=reward,
        default=_config.default_reward(action_mode),
    )
    low, high = _config.observation_bounds(
        episode_config, scenario_arg.world_size_m, vehicle_arg.max_aspect
    )
    step_s = float(episode_config["dt_s"]) * int(ticks_per_step)
    return NativeSpec(
        action_mode=action_mode,
        action_low=np.asarray(action_low, dtype=np.float32),
        action_high=np.asarray(action_high, dtype=np.float32),
        scenario=scenario_arg,
        vehicle=vehicle_arg,
        episode_config=episode_config,
        ticks_per_step=int(ticks_per_step),
        observation_space=gym.spaces.Box(low, high, dtype=np.float32),
        action_space=gym.spaces.Box(
            np.asarray(action_low, dtype=np.float32),
            np.asarray(action_high, dtype=np.float32),
            dtype=np.float32,
        ),
        # A bad dt_s or ticks_per_step is reported by the native batch, built next.
        render_fps=max(1, round(1.0 / step_s)) if step_s > 0 else 1,
    )


def checked_actions(
    actions: Any, shape: tuple[int, ...], low: np.ndarray, high: np.ndarray, what: str = "action"
) -> np.ndarray:
    """``actions`` as a float32 array of ``shape`` clipped into ``[low, high]``.

    Raises ``InvalidActionError`` for anything that is not an array of real numbers of that shape
    (complex, string, bool or object arrays included) and for NaN or infinity, naming the entry.
    Values outside the bounds are clipped in float64 first, so that a huge finite value is clipped
    rather than overflowing float32 to infinity.
    """
    try:
        a = np.asarray(actions)
    except (TypeError, ValueError) as e:
        raise InvalidActionError(f"{what} is not an array of numbers: {e}") from None
    if a.dtype == np.float32 and a.shape == shape and np.isfinite(a).all():
        # The common case: nothing can overflow, and the native batch clips into the same
        # bounds (in float64, which gives the float32 clip's values exactly).
        return a
    if a.dtype.kind not in "iuf":
        raise InvalidActionError(
            f"{what} must hold real numbers (an integer or float dtype), got dtype {a.dtype}"
        )
    if a.shape != shape:
        raise InvalidActionError(f"{what} must have shape {shape}, got {a.shape}")
    a = a.astype(np.float64, copy=False)
    finite = np.isfinite(a)
    if not finite.all():
        index = tuple(int(i) for i in np.argwhere(~finite)[0])
        raise InvalidActionError(
            f"{what}{list(index)} is {a[index]}; actions must be finite numbers"
        )
    return np.clip(a, low, high).astype(np.float32)


def draw_episode(
    rng: np.random.Generator, vehicles: _config.VehicleArg
) -> tuple[str | tuple[float, float], int]:
    """The vehicle and the core's episode seed of the next episode, drawn from ``rng``.

    Every environment starts its episodes through this, so that a lane seeded ``s`` of a
    vector env runs the episodes a single env seeded ``s`` runs.
    """
    vehicle = vehicles.sample(rng)
    return vehicle, _config.seed_from(rng)


class NativeEnv(gym.Env[np.ndarray, np.ndarray]):
    """A Gymnasium env over a native batch of one lane (see the subclasses)."""

    metadata: ClassVar[dict[str, Any]] = {"render_modes": ["human", "rgb_array"], "render_fps": 20}

    def __init__(
        self,
        *,
        render_mode: str | None = None,
        frame_size: tuple[int, int] = (600, 600),
        **kwargs: Any,
    ) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise InvalidConfigError(
                f"render_mode must be None or one of {self.metadata['render_modes']}, "
                f"got {render_mode!r}"
            )
        self.render_mode = render_mode
        spec = native_spec(record_trace=render_mode is not None, **kwargs)
        self._spec = spec
        self._scenario = spec.scenario
        self._vehicle = spec.vehicle
        self._episode_config = spec.episode_config
        self._native = spec.batch(1)
        self.observation_space = spec.observation_space
        self.action_space = spec.action_space
        self._action = np.zeros((1, self.action_space.shape[0]), dtype=np.float32)
        self._frame_size = (int(frame_size[0]), int(frame_size[1]))
        self.metadata = {**self.metadata, "render_fps": spec.render_fps}
        self._window: Any = None
        self._guard = ExclusiveGuard("environment")
        self._closed = False

    def _exclusive(self, call: Callable[[], Any]) -> Any:
        """Runs ``call`` holding the env's lock: another thread inside the env is an error."""
        if self._closed:
            raise CallOrderError("this environment is closed; make a new one to simulate again")
        with self._guard:
            return call()

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Starts an episode; the same ``seed`` gives the same episode, bit for bit.

        ``options`` may hold ``"vehicle"`` (any value of the ``vehicle`` keyword) for this episode.
        """
        return self._exclusive(lambda: self._reset(seed, options))

    def _reset(
        self, seed: int | None, options: dict[str, Any] | None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        vehicles = self._vehicle
        if options and "vehicle" in options:
            # Refused before the generator is reseeded: a bad vehicle changes nothing.
            vehicles = _config.resolve_vehicle(options["vehicle"])
            self._spec.check_fits(self._native, vehicles)
        super().reset(seed=seed)
        vehicle, episode_seed = draw_episode(self.np_random, vehicles)
        obs = self._native.reset([episode_seed], vehicles=[vehicle])
        info = self._info(ended=False)
        info["vehicle"] = self._native.lane_info(0)["vehicle"]
        if self.render_mode == "human":
            self.render()
        return obs[0].copy(), info

    def _checked_action(self, action: Any) -> np.ndarray:
        space = self.action_space
        self._action[0] = checked_actions(action, space.shape, space.low, space.high)
        return self._action

    def _step_native(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """One step of the native batch with ``action`` (checked), under the env's lock."""
        return self._exclusive(
            lambda: self._result(self._native.step(self._checked_action(action)))
        )

    def _info(self, ended: bool) -> dict[str, Any]:
        terms = self._native.reward_terms[0]
        info: dict[str, Any] = {
            "reward_terms": dict(zip(REWARD_TERM_NAMES, terms.tolist(), strict=True)),
            "outcome": self._native.outcomes()[0],
        }
        if ended:
            info["metrics"] = self._native.metrics(0)
            # The key stable-baselines3 (EvalCallback, Monitor users) reads at an episode's end.
            info["is_success"] = info["outcome"] == "parked"
        return info

    def _result(
        self, arrays: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]
    ) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        obs, rewards, terminated, truncated = arrays
        term, trunc = bool(terminated[0]), bool(truncated[0])
        info = self._info(ended=term or trunc)
        if self.render_mode == "human":
            self.render()
        return obs[0].copy(), float(rewards[0]), term, trunc, info

    def render(self) -> np.ndarray | None:
        """A top-down frame (``"rgb_array"``) or that frame in a window (``"human"``)."""
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode to make()")
            return None
        width, height = self._frame_size
        frame = self._exclusive(lambda: self._native.render_rgb(0, width, height))
        if self.render_mode == "rgb_array":
            return frame
        from adapark.rendering import Window

        if self._window is None:
            self._window = Window(self.metadata["render_fps"])
        self._window.show(frame)
        return None

    def close(self) -> None:
        """Closes the window and frees the episode; later calls raise ``CallOrderError``."""
        if self._window is not None:
            self._window.close()
            self._window = None
        if not self._closed:
            self._exclusive(self._native.close)
            self._closed = True

    def __getstate__(self) -> dict[str, Any]:
        state = self.__dict__.copy()
        state["_window"] = None
        return state

    @property
    def native(self) -> NativeBatch:
        """The native batch of one lane under this env."""
        return self._native
