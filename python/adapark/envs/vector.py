"""The native vector environments: every lane of a ``make_vec`` stepped by one Rust call.

``gymnasium.make_vec("adapark/Parking-v0", num_envs=N)`` and
``gymnasium.make_vec("adapark/InitialK-v0", num_envs=N)`` build these through the
registrations' ``vector_entry_point``. Each step is one call into the native batch with the GIL
released; from 64 lanes up the core spreads the lanes over the machine's cores.
"""

from __future__ import annotations

import abc
from collections.abc import Sequence
from typing import Any, ClassVar

import gymnasium as gym
import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from adapark import _config
from adapark._adapark import MAX_LANES, CallOrderError, InvalidConfigError
from adapark._guard import ExclusiveGuard
from adapark.envs import initial_k, parking
from adapark.envs._base import (
    OUTCOME_NAMES,
    REWARD_TERM_NAMES,
    NativeSpec,
    checked_actions,
    draw_episode,
    native_spec,
)
from adapark.envs._infos import grouped_info, lane_mask

_TIMEOUT = OUTCOME_NAMES.index("timeout")
_PARKED = OUTCOME_NAMES.index("parked")


def _autoreset_mode(mode: Any) -> AutoresetMode:
    try:
        return mode if isinstance(mode, AutoresetMode) else AutoresetMode(mode)
    except ValueError:
        raise InvalidConfigError(
            f"autoreset_mode must be one of {[m.value for m in AutoresetMode]} "
            f"(or gymnasium.vector.AutoresetMode), got {mode!r}"
        ) from None


class NativeVectorEnv(VectorEnv, abc.ABC):
    """A Gymnasium vector env over a native batch; built through its subclasses, one per env id.

    The keywords of a vector env, the same for both (the rest go to every lane, as to the
    single env): ``num_envs`` (1 to ``adapark.MAX_LANES``), ``max_episode_steps`` (None or a
    positive int, counted per lane as ``TimeLimit`` does), ``autoreset_mode`` (``"NextStep"``,
    Gymnasium's default, ``"SameStep"`` or ``"Disabled"``), ``copy`` (return fresh arrays,
    default True), ``render_mode`` (None or ``"rgb_array"``), ``frame_size`` (pixels, default
    600 × 600) and ``eta_max`` (the upper bound of the η actions).

    Lane ``i`` keeps its own generator, seeded like a single env's: ``reset(seed=s)`` seeds lane
    ``i`` with ``s + i`` (or takes a list of seeds, one per lane), and every later episode of
    the lane is drawn from that generator exactly as the single env draws its episodes after
    ``reset(seed=s + i)``. So lane ``i`` runs, bit for bit, the episodes of a single env (or of
    lane ``i`` of a ``SyncVectorEnv``) seeded ``s + i``, whatever the number of lanes and
    threads.

    ``infos`` are dicts of arrays with ``_key`` masks (Gymnasium's convention), kept cheap:

    - ``"reward_terms"``: a dict of float64 arrays, one per term of ``adapark.REWARD_TERM_NAMES``;
    - ``"outcome"``: uint8 codes into ``adapark.OUTCOME_NAMES`` (0 running, 1 parked,
      2 collision, 3 timeout, also when ``max_episode_steps`` truncated the episode);
    - ``"episode_seed"`` (uint64, after a reset, masked to the lanes that started an episode): the
      core's seed of the new episode;
    - ``"metrics"`` and ``"is_success"`` (bool: parked): the core's episode metrics and whether
      the episode parked, only for the lanes whose episode ended at this step (masked), as a
      single env's ``info["is_success"]`` reaches a ``SyncVectorEnv``'s infos; under
      ``SAME_STEP`` autoreset they are in ``"final_info"``, next to ``"final_obs"``.

    One vector env serves one thread at a time: a call (``reset``, ``step``, ``render``,
    ``set_vehicle``, ``set_planner``, ``close``) made while another thread is inside one raises
    ``CallOrderError`` and changes nothing. Two vector envs step in parallel from two threads.
    """

    metadata: ClassVar[dict[str, Any]] = {
        "render_modes": ["rgb_array"],
        "render_fps": 20,
        "autoreset_mode": AutoresetMode.NEXT_STEP,
    }

    def __init__(
        self,
        num_envs: int = 1,
        *,
        eta_max: float = _config.DEFAULT_ETA_MAX,
        max_episode_steps: int | None = None,
        autoreset_mode: AutoresetMode | str = AutoresetMode.NEXT_STEP,
        copy: bool = True,
        render_mode: str | None = None,
        frame_size: tuple[int, int] = (600, 600),
        **kwargs: Any,
    ) -> None:
        if not isinstance(num_envs, int | np.integer) or not 1 <= num_envs <= MAX_LANES:
            raise InvalidConfigError(
                f"num_envs must be an int in [1, {MAX_LANES}], got {num_envs!r}"
            )
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise InvalidConfigError(
                f"render_mode must be None or one of {self.metadata['render_modes']} for a "
                f"vector env, got {render_mode!r}"
            )
        if max_episode_steps is not None and (
            not isinstance(max_episode_steps, int | np.integer) or max_episode_steps < 1
        ):
            raise InvalidConfigError(
                f"max_episode_steps must be None or a positive int, got {max_episode_steps!r}"
            )
        self.num_envs = int(num_envs)
        self.render_mode = render_mode
        self.autoreset_mode = _autoreset_mode(autoreset_mode)
        self.max_episode_steps = None if max_episode_steps is None else int(max_episode_steps)
        self.copy = bool(copy)
        self._frame_size = (int(frame_size[0]), int(frame_size[1]))
        self._guard = ExclusiveGuard("vector environment")
        self._spec_kwargs = self._lane_spec(eta_max, kwargs)
        self._pending_spec: NativeSpec | None = None
        self._build(self._native_spec(self._spec_kwargs))
        n = self.num_envs
        self._rngs: list[np.random.Generator | None] = [None] * n
        self._lane_vehicles: list[_config.VehicleArg] = [self._spec.vehicle] * n
        self._episode_seeds = np.zeros(n, dtype=np.uint64)
        # Steps are counted globally; a lane's episode started at step _start[lane]. The time
        # limit is only evaluated from step _check_at (the earliest a lane can reach it).
        self._t = 0
        self._start = np.zeros(n, dtype=np.int64)
        self._check_at = 0
        self._autoreset = np.zeros(n, dtype=np.bool_)
        self._obs = np.zeros((n, *self.single_observation_space.shape), dtype=np.float32)
        self._started = False
        # The metrics of the lanes that ended at the last step, by lane (see ended_metrics).
        self._ended_metrics: dict[int, dict[str, Any]] = {}
        self._all = np.ones(n, dtype=np.bool_)
        self._all.flags.writeable = False
        self._term_masks = {f"_{name}": self._all for name in REWARD_TERM_NAMES}

    # -- threads ------------------------------------------------------------------------------

    @property
    def guard(self) -> ExclusiveGuard:
        """The env's exclusion guard: every call holds it, and a call made while another thread
        holds it raises ``CallOrderError``. Reentrant: ``with env.guard:`` makes several calls
        of this thread one, which no other thread can come between (the SB3 VecEnv holds it
        around ``step_async`` and ``step_wait``)."""
        return self._guard

    # -- construction ------------------------------------------------------------------------

    @abc.abstractmethod
    def _lane_spec(self, eta_max: float, kwargs: dict[str, Any]) -> dict[str, Any]:
        """The keywords of every lane's native spec: the env's keywords with its action mode
        and action bounds (each subclass is one env id)."""

    def _native_spec(self, kwargs: dict[str, Any]) -> NativeSpec:
        return native_spec(record_trace=self.render_mode is not None, **kwargs)

    def _build(self, spec: NativeSpec) -> None:
        self._spec = spec
        self._native = spec.batch(self.num_envs)
        self.single_observation_space = spec.observation_space
        self.single_action_space = spec.action_space
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.metadata = {
            **type(self).metadata,
            "render_fps": spec.render_fps,
            "autoreset_mode": self.autoreset_mode,
        }

    # -- lanes ------------------------------------------------------------------------------

    def _lane_seeds(self, seed: int | Sequence[int | None] | None) -> list[int | None]:
        n = self.num_envs
        if seed is None:
            return [None] * n
        if isinstance(seed, int | np.integer) and not isinstance(seed, bool):
            return [int(seed) + i for i in range(n)]
        seeds = list(seed)
        if len(seeds) != n:
            raise InvalidConfigError(
                f"seed must be None, an int or a list of {n} seeds (one per lane), "
                f"got {len(seeds)} seeds"
            )
        return seeds

    def _draw(
        self, lanes: Sequence[int], vehicles: Sequence[_config.VehicleArg] | None = None
    ) -> tuple[list[int], list[str | tuple[float, float]]]:
        """The episode seeds and vehicles of the next episodes of ``lanes``."""
        seeds: list[int] = []
        chosen: list[str | tuple[float, float]] = []
        for k, i in enumerate(lanes):
            rng = self._rngs[i]
            if rng is None:
                rng, _ = seeding.np_random()
                self._rngs[i] = rng
            vehicle, episode_seed = draw_episode(
                rng, self._lane_vehicles[i] if vehicles is None else vehicles[k]
            )
            seeds.append(episode_seed)
            chosen.append(vehicle)
        self._episode_seeds[list(lanes)] = seeds
        return seeds, chosen

    def _reset_lanes(
        self,
        lanes: np.ndarray,
        seeds: Sequence[int | None],
        vehicles: Sequence[_config.VehicleArg] | None = None,
    ) -> None:
        """Starts new episodes in ``lanes``; ``seeds[k]`` (not None) reseeds lane ``lanes[k]``."""
        for i, s in zip(lanes, seeds, strict=True):
            if s is not None:
                self._rngs[i], _ = seeding.np_random(int(s))
        lane_list = lanes.tolist()
        episode_seeds, chosen = self._draw(lane_list, vehicles)
        full = len(lane_list) == self.num_envs
        obs = self._native.reset(episode_seeds, lanes=None if full else lane_list, vehicles=chosen)
        self._obs[lanes] = obs[lanes]
        self._start[lanes] = self._t
        self._autoreset[lanes] = False

    def _apply_pending(self, every_lane: bool) -> None:
        """Rebuilds the native batch for a planner set since the last reset."""
        if self._pending_spec is None:
            return
        if not every_lane:
            raise CallOrderError(
                "a new planner applies to every lane: reset all lanes (no reset_mask)"
            )
        self._build(self._pending_spec)
        self._pending_spec = None
        self._started = False

    def _outputs(
        self, arrays: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Copies a native step's results out of the native buffers, with the time limit."""
        obs, rewards, terminated, truncated = arrays
        if self.copy:
            self._obs = obs.copy()
        else:
            np.copyto(self._obs, obs)
        truncated = truncated.copy()
        self._t += 1
        limit = self.max_episode_steps
        if limit is not None and self._t >= self._check_at:
            self._check_at = int(self._start.min()) + limit
            if self._t >= self._check_at:
                truncated |= self._t - self._start >= limit
        terminated = terminated.copy()
        return rewards.astype(np.float64), terminated, truncated, terminated | truncated

    def _step_info(self, infos: dict[str, Any]) -> dict[str, Any]:
        """Reward terms and outcome codes of every lane, from the native buffers."""
        terms = self._native.reward_terms.T.copy()
        infos["reward_terms"] = {
            **self._term_masks,
            **dict(zip(REWARD_TERM_NAMES, terms, strict=True)),
        }
        infos["_reward_terms"] = self._all
        infos["outcome"] = self._native.outcome_codes.copy()
        infos["_outcome"] = self._all
        return infos

    @staticmethod
    def _timeouts(infos: dict[str, Any], truncated: np.ndarray) -> dict[str, Any]:
        """Marks the lanes the time limit truncated with the outcome ``"timeout"``."""
        codes = infos["outcome"]
        codes[truncated & (codes == 0)] = _TIMEOUT
        return infos

    def _metrics(self, infos: dict[str, Any], lanes: np.ndarray) -> dict[str, Any]:
        lane_list = lanes.tolist()
        self._ended_metrics = {i: self._native.metrics(i) for i in lane_list}
        if lane_list:
            infos["metrics"] = grouped_info(
                [self._ended_metrics[i] for i in lane_list], lane_list, self.num_envs
            )
            infos["_metrics"] = lane_mask(lane_list, self.num_envs)
            success = np.zeros(self.num_envs, dtype=np.bool_)
            success[lanes] = infos["outcome"][lanes] == _PARKED
            infos["is_success"], infos["_is_success"] = success, infos["_metrics"].copy()
        return infos

    # -- Gymnasium API -----------------------------------------------------------------------

    def reset(
        self,
        *,
        seed: int | Sequence[int | None] | None = None,
        options: dict[str, Any] | None = None,
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """Starts an episode in every lane (or in ``options["reset_mask"]``'s lanes).

        ``seed``: None (lanes keep, or randomly create, their generators), an int ``s`` (lane
        ``i`` seeded ``s + i``) or a list with one seed (or None) per lane. ``options`` may hold
        ``"vehicle"`` (any value of the ``vehicle`` keyword, for the episodes started by this
        call) and ``"reset_mask"`` (a bool array of the lanes to reset).
        """
        with self._guard:
            return self._reset(seed, options)

    def _reset(
        self, seed: int | Sequence[int | None] | None, options: dict[str, Any] | None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        seeds = self._lane_seeds(seed)
        options = dict(options or {})
        mask = options.pop("reset_mask", None)
        # Bad options are refused before anything changes.
        resolved = None
        if "vehicle" in options:
            resolved = _config.resolve_vehicle(options.pop("vehicle"))
            self._spec.check_fits(self._native, resolved)
        if options:
            raise InvalidConfigError(
                f"unknown reset options {sorted(options)}; use 'vehicle' and 'reset_mask'"
            )
        self._apply_pending(every_lane=mask is None or bool(np.all(mask)))
        if mask is None:
            lanes = np.arange(self.num_envs)
        else:
            mask = np.asarray(mask)
            if mask.dtype != np.bool_ or mask.shape != (self.num_envs,) or not mask.any():
                raise InvalidConfigError(
                    f"options['reset_mask'] must be a bool array of shape ({self.num_envs},) "
                    "with at least one True"
                )
            if not self._started:
                raise CallOrderError("the first reset() must reset every lane (no reset_mask)")
            lanes = np.flatnonzero(mask)
        vehicles = None if resolved is None else [resolved] * len(lanes)
        if self.copy:
            self._obs = self._obs.copy()  # the last step returned the current one
        self._reset_lanes(lanes, [seeds[i] for i in lanes], vehicles)
        self._started = True
        infos = self._step_info({})
        seed_mask = np.zeros(self.num_envs, dtype=np.bool_)
        seed_mask[lanes] = True
        infos["episode_seed"] = self._episode_seeds.copy()
        infos["_episode_seed"] = seed_mask
        return self._obs, infos

    def _actions(self, actions: Any) -> np.ndarray:
        space = self.action_space
        return checked_actions(actions, space.shape, space.low, space.high, "actions")

    def step(
        self, actions: Any
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """Steps every lane in one native call; see the class docstring for ``infos``."""
        with self._guard:
            return self._step(actions)

    def _step(
        self, actions: Any
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        if not self._started:
            raise CallOrderError("call reset() before step()")
        a = self._actions(actions)
        infos: dict[str, Any] = {}
        self._ended_metrics = {}
        if self.autoreset_mode == AutoresetMode.NEXT_STEP:
            restart = self._autoreset
            if restart.any():
                lanes = np.flatnonzero(restart)
                seeds, vehicles = self._draw(lanes.tolist())
                arrays = self._native.step(a, restart=restart, seeds=seeds, vehicles=vehicles)
                self._start[lanes] = self._t + 1
                infos["episode_seed"] = self._episode_seeds.copy()
                infos["_episode_seed"] = restart
            else:
                arrays = self._native.step(a)
            rewards, terminated, truncated, done = self._outputs(arrays)
            self._autoreset = done
            self._step_info(infos)
            if done.any():
                self._metrics(self._timeouts(infos, truncated), np.flatnonzero(done))
            return self._obs, rewards, terminated, truncated, infos
        if self._autoreset.any():
            raise CallOrderError(
                f"lanes {np.flatnonzero(self._autoreset).tolist()} have ended; reset them "
                "(options={'reset_mask': ...}) before stepping again (autoreset_mode is DISABLED)"
            )
        rewards, terminated, truncated, done = self._outputs(self._native.step(a))
        if not done.any():
            self._step_info(infos)
        elif self.autoreset_mode == AutoresetMode.DISABLED:
            self._autoreset = done
            self._metrics(self._timeouts(self._step_info(infos), truncated), np.flatnonzero(done))
        else:
            lanes = np.flatnonzero(done)
            final_obs = np.full(self.num_envs, None, dtype=object)
            for i in lanes.tolist():
                final_obs[i] = self._obs[i].copy()
            final = self._metrics(self._timeouts(self._step_info({}), truncated), lanes)
            final["_reward_terms"] = final["_outcome"] = done
            self._reset_lanes(lanes, [None] * len(lanes))
            self._step_info(infos)
            infos["final_obs"], infos["_final_obs"] = final_obs, done
            infos["final_info"], infos["_final_info"] = final, done
            infos["episode_seed"] = self._episode_seeds.copy()
            infos["_episode_seed"] = done
        return self._obs, rewards, terminated, truncated, infos

    def render(self) -> tuple[np.ndarray, ...] | None:
        """The frame of every lane (``render_mode="rgb_array"``), as ``SyncVectorEnv`` does."""
        if self.render_mode is None:
            gym.logger.warn("render() called without a render_mode; pass render_mode to make_vec()")
            return None
        with self._guard:
            return tuple(self.render_lane(i) for i in range(self.num_envs))

    def render_lane(self, lane: int) -> np.ndarray:
        """The frame of one lane, a height × width × 3 uint8 array."""
        width, height = self._frame_size
        with self._guard:
            return self._native.render_rgb(int(lane), width, height)

    # -- what users set ----------------------------------------------------------------------

    def lane_vehicle(self, lane: int) -> Any:
        """The ``vehicle`` value lane ``lane`` draws its episodes' vehicles from."""
        v = self._lane_vehicles[lane]
        return v.choices[0] if not v.random else list(v.choices)

    def set_vehicle(self, vehicle: Any, lanes: Sequence[int] | None = None) -> None:
        """Draws the vehicles of the next episodes of ``lanes`` (all) from ``vehicle``.

        ``vehicle`` is any value of the ``vehicle`` keyword; it applies from each lane's next
        reset (automatic or not), and the observation bounds are not widened.
        """
        resolved = _config.resolve_vehicle(vehicle)
        with self._guard:
            self._spec.check_fits(self._native, resolved)
            for i in range(self.num_envs) if lanes is None else lanes:
                self._lane_vehicles[int(i)] = resolved

    @property
    def planner(self) -> str:
        """The planner variant of the episodes (``"adaptive"``, ``"dimension-aware"``,
        ``"static"``)."""
        spec = self._pending_spec or self._spec
        return str(spec.episode_config["planner"]["variant"])

    def set_planner(self, planner: str) -> None:
        """Switches the planner variant of every lane from the next ``reset()``."""
        with self._guard:
            spec_kwargs = {**self._spec_kwargs, "planner": planner}
            self._pending_spec = self._native_spec(spec_kwargs)
            self._spec_kwargs = spec_kwargs

    @property
    def native(self) -> Any:
        """The native batch under this env (``adapark.NativeBatch``)."""
        return self._native

    # -- per-lane resets and results (what adapark.sb3 builds on) ---------------------------

    def reset_lanes(
        self,
        seeds: Sequence[int | None],
        vehicles: Sequence[Any | None] | None = None,
    ) -> np.ndarray:
        """Starts an episode in every lane, with per-lane seeds and vehicles; returns a copy of
        the observations.

        ``reset(seed=..., options=...)`` with what it cannot say: ``seeds[i]`` (not None)
        reseeds lane ``i`` as ``reset(seed=[...])`` does; ``vehicles[i]`` (any value of the
        ``vehicle`` keyword, or None for the lane's own) is the vehicle of lane ``i``'s new
        episode only. A planner set since the last reset applies. ``episode_seeds`` then holds
        the core's seeds of the new episodes.
        """
        with self._guard:
            n = self.num_envs
            if len(seeds) != n or (vehicles is not None and len(vehicles) != n):
                raise InvalidConfigError(f"reset_lanes takes one seed (and vehicle) per lane ({n})")
            self._apply_pending(every_lane=True)
            resolved = None
            if vehicles is not None:
                resolved = [
                    self._lane_vehicles[i] if v is None else _config.resolve_vehicle(v)
                    for i, v in enumerate(vehicles)
                ]
                for v in set(resolved):
                    self._spec.check_fits(self._native, v)
            self._reset_lanes(np.arange(n), list(seeds), resolved)
            self._started = True
            return self._obs.copy()

    @property
    def episode_seeds(self) -> np.ndarray:
        """The core's seed of every lane's current episode (uint64, a copy); the same values as
        the ``"episode_seed"`` infos."""
        return self._episode_seeds.copy()

    @property
    def ended_metrics(self) -> dict[int, dict[str, Any]]:
        """The core's metrics of the lanes whose episode ended at the last ``step``, by lane
        (empty when none ended); under ``SAME_STEP`` the lanes have been reset since, so these
        are the ended episodes' metrics, as in ``infos["final_info"]["metrics"]``."""
        return dict(self._ended_metrics)

    def close_extras(self, **kwargs: Any) -> None:
        """Frees the lanes; later calls raise ``CallOrderError``."""
        with self._guard:
            self._native.close()


class ParkingVectorEnv(NativeVectorEnv):
    """``adapark/Parking-v0`` as a native vector env: ``make_vec("adapark/Parking-v0", N)``.

    Takes the keywords of ``ParkingEnv`` (``action_mode``, ``scenario``, ``vehicle``,
    ``reverse``, ``sensor_noise``, ``ticks_per_step``, ``planner``, ``eta_max``, ``config``,
    ``render_mode`` — ``"rgb_array"`` only — and ``frame_size``) and those of a vector env
    (:class:`NativeVectorEnv`): ``max_episode_steps`` (the registration's 2400 through
    ``make_vec``; counted per lane, as ``TimeLimit`` does), ``autoreset_mode`` (``"NextStep"``,
    Gymnasium's default, ``"SameStep"`` or ``"Disabled"``) and ``copy`` (return fresh arrays,
    default True).
    """

    def __init__(self, num_envs: int = 1, action_mode: str = "eta", **kwargs: Any) -> None:
        self.action_mode = action_mode
        super().__init__(num_envs, **kwargs)

    def _lane_spec(self, eta_max: float, kwargs: dict[str, Any]) -> dict[str, Any]:
        low, high = parking.action_bounds(self.action_mode, eta_max)
        return {"action_mode": self.action_mode, "action_low": low, "action_high": high, **kwargs}


class InitialKVectorEnv(NativeVectorEnv):
    """``adapark/InitialK-v0`` as a native vector env: each step runs every lane's episode to
    its end in Rust (one episode per step and lane).

    Takes the keywords of ``InitialKEnv`` and those of a vector env (:class:`NativeVectorEnv`):
    ``max_episode_steps`` (None through ``make_vec``), ``autoreset_mode`` and ``copy``. Under
    ``NEXT_STEP`` every other step only resets (Gymnasium's semantics, with every episode one
    step long); ``SAME_STEP`` runs an episode per lane at every step.
    """

    def _lane_spec(self, eta_max: float, kwargs: dict[str, Any]) -> dict[str, Any]:
        low, high = initial_k.action_bounds(eta_max, kwargs)
        return {"action_mode": "initial_k", "action_low": low, "action_high": high, **kwargs}
