"""Native module of adapark (Rust, pyo3). Private: use the package ``adapark``."""

from collections.abc import Mapping
from typing import Any, Final, Self, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "ACTION_MODES",
    "DEFAULT_ETA",
    "DEFAULT_ETA_MAX",
    "DELTA_K_MAX",
    "INITIAL_K_RANGE",
    "K_OBS_MAX",
    "MAX_LANES",
    "MAX_SCENARIO_DRAWS",
    "MAX_TICKS_PER_STEP",
    "OBS_NAMES",
    "OBS_SIZE",
    "OUTCOME_NAMES",
    "REWARD_PRESETS",
    "REWARD_TERM_NAMES",
    "SPEED_OBS_MAX",
    "AdaparkError",
    "CallOrderError",
    "InvalidActionError",
    "InvalidConfigError",
    "InvalidScenarioError",
    "InvalidVehicleError",
    "MamdaniSystem",
    "NativeBatch",
    "__version__",
    "default_config_json",
    "default_generator_json",
    "generate_scenario",
    "generator_world_size",
    "membership_degrees",
    "observation_bounds",
    "scenario_json",
    "scenario_names",
    "simulate",
    "validate_scenario",
    "vehicle_fields_json",
    "vehicle_presets",
    "vehicle_spec",
]

__version__: Final[str]
OBS_SIZE: Final[int]
OBS_NAMES: Final[list[str]]
REWARD_TERM_NAMES: Final[list[str]]
OUTCOME_NAMES: Final[list[str]]
DEFAULT_ETA: Final[float]
#: Largest η (m²) of the ``"eta"`` action space by default: five times ``DEFAULT_ETA``.
DEFAULT_ETA_MAX: Final[float]
#: Bound of each ΔKi of the ``"delta_k"`` action space.
DELTA_K_MAX: Final[float]
#: Range of the initial Ki of the ``"initial_k"`` action space (eq. (8) then clamps them).
INITIAL_K_RANGE: Final[tuple[float, float]]
#: Upper bound of the K observations unless the vehicle's L/W is larger.
K_OBS_MAX: Final[float]
#: Bound of the speed observation, m/s (the largest cruise speed of a vehicle).
SPEED_OBS_MAX: Final[float]
#: Largest ``num_lanes`` of a ``NativeBatch``.
MAX_LANES: Final[int]
#: Largest ``ticks_per_step`` of a ``NativeBatch``.
MAX_TICKS_PER_STEP: Final[int]
#: Most generated scenarios drawn for one episode before a blocked start is an error.
MAX_SCENARIO_DRAWS: Final[int]
#: Each action mode's name to ``dim`` (int), ``low`` and ``high`` (default bounds, lists of
#: float; η up to ``DEFAULT_ETA_MAX``) and ``agent`` (bool: a Gymnasium env exposes it).
ACTION_MODES: Final[dict[str, dict[str, Any]]]
#: Each reward preset's name (``"shaped"``, ``"success"``) to its weights by field
#: (``progress``, ``clearance``, ``time``, ``success``, ``collision``; floats).
REWARD_PRESETS: Final[dict[str, dict[str, float]]]

#: A vehicle: a preset name, ``(L, W)`` in metres, a mapping of vehicle fields (``name``,
#: ``length_m``, ``width_m``, ``wheelbase_m``, ``rear_overhang_m``, ``front_overhang_m``,
#: ``max_steer_rad``, ``max_steer_rate_rad_s``, ``cruise_speed_m_s``; those left out from the
#: nearest preset) or the JSON text of one (starting with ``{``; a complete VehicleSpec too).
_VehicleLike = str | tuple[float, float] | Mapping[str, Any]

class AdaparkError(Exception):
    """Base class of every error raised by adapark."""

class InvalidVehicleError(AdaparkError, ValueError):
    """The vehicle cannot be simulated (unknown preset, impossible dimensions)."""

class InvalidScenarioError(AdaparkError, ValueError):
    """The scenario cannot be loaded (the message names the file and the field)."""

class InvalidActionError(AdaparkError, ValueError):
    """An action has the wrong shape or holds NaN or infinity."""

class InvalidConfigError(AdaparkError, ValueError):
    """A setting is invalid."""

class CallOrderError(AdaparkError, RuntimeError):
    """Methods called in the wrong order (step before reset, after the end)."""

@final
class NativeBatch:
    """Lanes of parking episodes stepped together in Rust.

    ``scenario``: an embedded name, a path to a JSON file or scenario JSON text; ``generator``:
    GeneratorConfig JSON text (a fresh scenario per reset from the lane's seed), overriding
    ``scenario``. ``vehicle``: a preset name, ``(L, W)``, a mapping of vehicle fields or their
    JSON text. ``config_json``: EpisodeConfig JSON (missing fields default; ``planner.parking``,
    the parking controller of configs written before v0.2.0, may be ``"planned"``, the only one,
    and ``"reactive"`` raises ``InvalidConfigError``). ``action_mode``: ``"eta"``,
    ``"delta_k"``, ``"steer"``, ``"initial_k"`` or ``"planner"`` (no action). Actions are
    clipped into ``[action_low, action_high]`` (empty: no clipping). Output arrays are owned by
    the batch and overwritten by every ``reset``/``step``.

    A generated scenario whose start overlaps something for the lane's vehicle is drawn again
    from seeds derived from the lane's seed (up to 64 times). ``num_lanes`` is checked against
    the memory available before anything is allocated; an integer argument (``num_lanes``,
    ``ticks_per_step``, ``seeds``, ``lanes``, ``lane``, ``width``, ``height``) that is not an int in
    its range (negative and huge ints included) raises ``InvalidConfigError`` naming it. A call
    (any method or property) while another thread is inside ``reset``/``step``/``run_to_end``
    raises ``CallOrderError``.
    """

    def __new__(
        cls,
        num_lanes: int,
        scenario: str = "paper-static",
        vehicle: _VehicleLike = "i20",
        config_json: str = "{}",
        action_mode: str = "eta",
        action_low: list[float] = ...,
        action_high: list[float] = ...,
        ticks_per_step: int = 1,
        generator: str | None = None,
    ) -> Self: ...
    @property
    def num_lanes(self) -> int: ...
    @property
    def action_mode(self) -> str: ...
    @property
    def action_dim(self) -> int: ...
    @property
    def ticks_per_step(self) -> int: ...
    @property
    def config_json(self) -> str: ...
    @property
    def observations(self) -> npt.NDArray[np.float32]: ...
    @property
    def rewards(self) -> npt.NDArray[np.float32]: ...
    @property
    def terminated(self) -> npt.NDArray[np.bool_]: ...
    @property
    def truncated(self) -> npt.NDArray[np.bool_]: ...
    @property
    def reward_terms(self) -> npt.NDArray[np.float64]: ...
    @property
    def outcome_codes(self) -> npt.NDArray[np.uint8]:
        """Outcome of each lane after the last call, an index into ``OUTCOME_NAMES``."""
    def reset(
        self,
        seeds: list[int],
        lanes: list[int] | None = None,
        vehicles: list[_VehicleLike] | None = None,
    ) -> npt.NDArray[np.float32]:
        """Starts the lanes (all, or ``lanes``) with one seed each; returns the observations."""

    def step(
        self,
        actions: npt.NDArray[np.float32] | None = None,
        restart: npt.NDArray[np.bool_] | None = None,
        seeds: list[int] | None = None,
        vehicles: list[_VehicleLike] | None = None,
    ) -> tuple[
        npt.NDArray[np.float32],
        npt.NDArray[np.float32],
        npt.NDArray[np.bool_],
        npt.NDArray[np.bool_],
    ]:
        """Steps every lane (GIL released): observations, rewards, terminated, truncated.

        Lanes marked in ``restart`` (a bool mask of the lanes) start a new episode instead, with
        one seed (and vehicle) each from ``seeds`` (``vehicles``), in lane order: their row of
        ``actions`` is ignored, their reward is 0, their flags false and their observation the
        new episode's first (Gymnasium's next-step autoreset in one call).
        """

    def run_to_end(
        self,
    ) -> tuple[
        npt.NDArray[np.float32],
        npt.NDArray[np.float32],
        npt.NDArray[np.bool_],
        npt.NDArray[np.bool_],
    ]:
        """Runs every lane to its end under the configured planner (GIL released)."""

    def close(self) -> None:
        """Drops the episodes; every later call but the array getters raises CallOrderError."""
    @property
    def closed(self) -> bool: ...
    def check_vehicles(self, vehicles: list[_VehicleLike]) -> None:
        """Raises ``InvalidScenarioError`` naming the vehicle and the scenario unless every one of
        ``vehicles`` can start an episode in the batch's scenario (the episode seeded 0;
        generated scenarios drawn again as at a reset), ``InvalidVehicleError`` for an
        impossible vehicle."""
    def outcomes(self) -> list[str]: ...
    def metrics(self, lane: int) -> dict[str, Any]:
        """The core's metrics of the lane's episode so far: ``steps``, ``path_length_m``,
        ``min_clearance_m``, ``final_position_error_m``, ``final_heading_error_rad``,
        ``steering_effort_rad``, ``avoiding_ticks``, ``final_k``, ``stalled``, ``collided_with``,
        ``gear_changes`` (direction changes), ``time_to_park_s`` (``None`` unless parked),
        ``plans`` (plans the parking manoeuvre made, found or not), ``handover_s`` (time of the
        hand-over from the approach to the manoeuvre, s; ``None`` while the approach lasts),
        ``failure_phase`` (``"approach"`` or ``"manoeuvre"``) and ``failure_cause``
        (``"obstacle"``, ``"parked_car"``, ``"moving_obstacle"``, ``"wall"`` or ``"kerb"`` on a
        collision; ``"no_plan"``, ``"blocked"``, ``"stalled"`` or ``"timeout"``): where and why
        the episode ended unparked, both ``None`` when parked or running."""
        ...
    def lane_info(self, lane: int) -> dict[str, Any]: ...
    def trace(self, lane: int) -> dict[str, npt.NDArray[Any]]: ...
    def scenario_json(self, lane: int) -> str: ...
    def render_rgb(
        self, lane: int = 0, width: int = 600, height: int = 600
    ) -> npt.NDArray[np.uint8]: ...
    def __reduce__(self) -> tuple[Any, ...]: ...
    def __setstate__(self, state: list[dict[str, Any]]) -> None: ...
    def __copy__(self) -> NativeBatch: ...
    def __deepcopy__(self, memo: Any) -> NativeBatch: ...

@final
class MamdaniSystem:
    """A Mamdani fuzzy system built from the JSON text of its serde form."""

    def __new__(cls, spec_json: str) -> Self: ...
    @property
    def num_inputs(self) -> int: ...
    def to_json(self) -> str: ...
    def evaluate(self, inputs: list[float]) -> tuple[float, bool, float]:
        """Crisp output, whether a rule fired, the largest firing strength."""

    def evaluate_many(self, inputs: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...
    def __reduce__(self) -> tuple[Any, ...]: ...

def membership_degrees(mf_json: str, x: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]: ...
def observation_bounds(
    max_range_m: float, world_size_m: tuple[float, float], max_aspect: float
) -> tuple[list[float], list[float]]:
    """Lower and upper bounds of the 26 observations (float64; see ``OBS_NAMES``)."""

def simulate(
    scenario: str = "paper-static",
    vehicle: _VehicleLike = "i20",
    config_json: str = "{}",
    seed: int = 0,
    generator: str | None = None,
    frame_size: tuple[int, int] | None = None,
) -> dict[str, Any]:
    """Runs one episode under the planner: outcome, metrics (as ``NativeBatch.metrics``), trace,
    vehicle, config, scenario, bodies, goal, corners, k_bounds, seed (and frame when
    ``frame_size`` is given)."""

def vehicle_presets() -> list[dict[str, Any]]: ...
def scenario_names() -> list[str]: ...
def scenario_json(name_or_path: str) -> str: ...
def generate_scenario(
    generator_json: str = "{}", seed: int = 0, car_length_m: float = 4.5
) -> str: ...
def generator_world_size(
    generator_json: str = "{}", car_length_m: float = 20.0
) -> tuple[float, float]: ...
def validate_scenario(text: str, source: str = "scenario JSON") -> str: ...
def default_config_json() -> str: ...
def default_generator_json() -> str:
    """The scenario generator's fields with their defaults, as JSON."""

def vehicle_spec(vehicle: _VehicleLike) -> dict[str, Any]:
    """The complete specification of a vehicle (the fields left out of a mapping or JSON text
    filled from the nearest preset); ``InvalidVehicleError`` naming the field if it is bad."""

def vehicle_fields_json(fields: Mapping[str, Any]) -> str:
    """The JSON text (keys sorted) of a vehicle given by a mapping of its fields, which every
    vehicle argument takes as it takes the mapping. Checks the types only (``InvalidVehicleError``
    naming the field); ``vehicle_spec`` checks the rest."""
