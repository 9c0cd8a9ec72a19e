"""stable-baselines3 on the native batch: a ``VecEnv`` whose lanes are stepped by one Rust call,
and the reusable wrappers and callbacks that ``adapark train`` builds on.

::

    from stable_baselines3 import PPO
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize
    from adapark.sb3 import ParkingVecEnv

    env = VecNormalize(VecMonitor(ParkingVecEnv(256, vehicle="random")))
    model = PPO("MlpPolicy", env).learn(100_000)

- :class:`ParkingVecEnv` (:mod:`adapark.sb3.vec_env`): the VecEnv over the native vector env;
- :class:`ConcatVecEnv`, :class:`UnitActionVecEnv` (:mod:`adapark.sb3.wrappers`): several
  VecEnvs with the same spaces as one; actions in [-1, 1] mapped onto the action box;
- :class:`SeededEvalCallback` (:mod:`adapark.sb3.callbacks`): ``EvalCallback`` on the same
  episodes every time.

Needs stable-baselines3 (``pip install adapark[sb3]``).
"""

from adapark.sb3.callbacks import SeededEvalCallback
from adapark.sb3.vec_env import LANE_METHODS, SETTABLE_ATTRS, ParkingVecEnv
from adapark.sb3.wrappers import ConcatVecEnv, UnitActionVecEnv

__all__ = [
    "LANE_METHODS",
    "SETTABLE_ATTRS",
    "ConcatVecEnv",
    "ParkingVecEnv",
    "SeededEvalCallback",
    "UnitActionVecEnv",
]
