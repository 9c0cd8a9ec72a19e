"""The Gymnasium environments."""

from adapark.envs.initial_k import InitialKEnv
from adapark.envs.parking import ACTION_MODES, ParkingEnv

__all__ = ["ACTION_MODES", "InitialKEnv", "ParkingEnv"]
