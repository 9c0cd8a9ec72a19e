"""Scale-out on a Ray cluster: the bench's episodes as Ray tasks, RLlib training on the native
vector env, and Ray Tune sweeps of the stable-baselines3 trainer.

Ray is an optional extra (``pip install "adapark[ray]"``); nothing outside this package imports
it. Each entry point says, in one :class:`adapark.AdaparkError`, what to install or start when
Ray, the cluster or the package on the cluster's workers is missing.
"""

from adapark.distributed.cluster import connect, require_ray
from adapark.distributed.executor import Executor, LocalExecutor, RayExecutor

__all__ = ["Executor", "LocalExecutor", "RayExecutor", "connect", "require_ray"]
