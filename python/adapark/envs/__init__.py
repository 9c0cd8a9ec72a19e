"""The Gymnasium environments: single (``gymnasium.make``) and native vector
(``gymnasium.make_vec``)."""

from adapark.envs.initial_k import InitialKEnv
from adapark.envs.parking import ACTION_MODES, ParkingEnv
from adapark.envs.vector import InitialKVectorEnv, NativeVectorEnv, ParkingVectorEnv

__all__ = [
    "ACTION_MODES",
    "InitialKEnv",
    "InitialKVectorEnv",
    "NativeVectorEnv",
    "ParkingEnv",
    "ParkingVectorEnv",
]
