"""The paper's planners as policies with a stable-baselines3-style ``predict``.

Each baseline acts in ``adapark/Parking-v0`` with ``action_mode="eta"`` and names the
``planner`` variant its env must use in :attr:`Baseline.env_kwargs`, so one benchmark loop
serves baselines and trained models alike::

    import gymnasium as gym
    from adapark.baselines import PaperAdaptivePlanner

    policy = PaperAdaptivePlanner()
    env = gym.make("adapark/Parking-v0", **policy.env_kwargs, vehicle="range-rover")
    obs, _ = env.reset(seed=0)
    action, _ = policy.predict(obs)

- :class:`StaticPlanner`: memberships fixed at the Hyundai i20's values, Ki = 1, η = 0
  (``planner="static"``; the paper's Fig. 5 baseline);
- :class:`DimensionAwarePlanner`: memberships from the actual car, Ki = 1, η = 0
  (``planner="dimension-aware"``);
- :class:`PaperAdaptivePlanner`: memberships from the car and Ki adapted by eq. (12) with a
  given η (``planner="adaptive"``).
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from adapark._adapark import DEFAULT_ETA, OBS_SIZE, InvalidActionError, InvalidConfigError


def observation_batch(observation: Any, dtype: Any = None) -> tuple[np.ndarray, bool]:
    """One observation (26,) or a batch (n, 26) as a batch (n, 26), and whether it was one."""
    obs = np.asarray(observation, dtype=dtype)
    if obs.shape == (OBS_SIZE,):
        return obs[None], True
    if obs.ndim == 2 and obs.shape[1] == OBS_SIZE:
        return obs, False
    raise InvalidActionError(
        f"observation must have shape ({OBS_SIZE},) or (n, {OBS_SIZE}), got {obs.shape}"
    )


class Baseline:
    """A fixed η policy; subclasses choose η and the planner variant."""

    planner: ClassVar[str] = "adaptive"

    def __init__(self, eta: float | tuple[float, float, float] = 0.0) -> None:
        values = np.broadcast_to(np.asarray(eta, dtype=np.float32), (3,)).copy()
        if not np.all(np.isfinite(values)) or np.any(values < 0):
            raise InvalidConfigError(f"eta must be finite and >= 0, got {eta!r}")
        self.eta = values

    @property
    def env_kwargs(self) -> dict[str, Any]:
        """Keywords of ``Parking-v0`` under which this baseline is what it claims to be."""
        return {"action_mode": "eta", "planner": self.planner}

    def predict(
        self,
        observation: np.ndarray,
        state: Any = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = True,
    ) -> tuple[np.ndarray, None]:
        """The action for one observation (26,) or a batch (n, 26), and no recurrent state."""
        batch, single = observation_batch(observation)
        if single:
            return self.eta.copy(), None
        return np.tile(self.eta, (len(batch), 1)), None

    def __repr__(self) -> str:
        return f"{type(self).__name__}(eta={self.eta.tolist()})"


class StaticPlanner(Baseline):
    """Fixed memberships (Hyundai i20), Ki = 1, η = 0; use with ``planner="static"``."""

    planner: ClassVar[str] = "static"

    def __init__(self) -> None:
        super().__init__(0.0)


class DimensionAwarePlanner(Baseline):
    """Memberships from the car's L and W, Ki = 1, η = 0; use with
    ``planner="dimension-aware"``."""

    planner: ClassVar[str] = "dimension-aware"

    def __init__(self) -> None:
        super().__init__(0.0)


class PaperAdaptivePlanner(Baseline):
    """The paper's adaptive planner: eq. (12) with learning rates ``eta`` (m², default
    :data:`adapark.DEFAULT_ETA`); use with ``planner="adaptive"``."""

    planner: ClassVar[str] = "adaptive"

    def __init__(self, eta: float | tuple[float, float, float] = DEFAULT_ETA) -> None:
        super().__init__(eta)


BASELINES: dict[str, type[Baseline]] = {
    "static": StaticPlanner,
    "dimension-aware": DimensionAwarePlanner,
    "adaptive": PaperAdaptivePlanner,
}
