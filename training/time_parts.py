"""Where ``adapark train`` spends its time: a short run with the parts timed.

    python training/time_parts.py training/delta_k_ppo_planned_sizes_notime.json 400000
    python training/time_parts.py training/delta_k_ppo_planned_sizes_notime_shipped.json 300000 \\
        '{"n_eval_episodes": 64}'

Wraps, for the length of one run, the functions that make up stable-baselines3's PPO loop with
a timer: the rollout (``collect_rollouts``) and inside it the policy's forward pass (rollout
inference), the env step under VecNormalize (and the native batch's own ``step`` under that),
the rollout buffer's ``add``; GAE (``compute_returns_and_advantage``); the optimisation
(``train``) and inside it the forward passes of the minibatches (``evaluate_actions``),
``backward`` and Adam's ``step``; the evaluation callback and the logger. Prints seconds and
shares of the wall time. The timers cost a little (a few µs a call): compare the shares, and
take throughput from ``adapark train`` or ``training/speed.py``.
"""

from __future__ import annotations

import collections
import functools
import json
import sys
import time
from typing import Any

import torch
from adapark.envs.vector import NativeVectorEnv
from adapark.sb3 import SeededEvalCallback
from adapark.train import load_config, train
from stable_baselines3 import PPO
from stable_baselines3.common.buffers import RolloutBuffer
from stable_baselines3.common.logger import Logger
from stable_baselines3.common.policies import ActorCriticPolicy
from stable_baselines3.common.vec_env import VecNormalize

SECONDS: dict[str, float] = collections.defaultdict(float)
CALLS: collections.Counter[str] = collections.Counter()

#: (owner, method, label) of every timed part.
PARTS = (
    (PPO, "collect_rollouts", "rollout (all)"),
    (ActorCriticPolicy, "forward", "  rollout inference"),
    (VecNormalize, "step_wait", "  env step under VecNormalize (training and evaluation)"),
    (NativeVectorEnv, "step", "    native batches' step"),
    (RolloutBuffer, "add", "  rollout buffer add"),
    (RolloutBuffer, "compute_returns_and_advantage", "  GAE"),
    (PPO, "train", "optimisation (all)"),
    (ActorCriticPolicy, "evaluate_actions", "  minibatch forward"),
    (torch.Tensor, "backward", "  backward"),
    (torch.optim.Adam, "step", "  Adam step"),
    (SeededEvalCallback, "_on_step", "evaluation callback"),
    (Logger, "dump", "logger"),
)


def timed(owner: Any, name: str, label: str) -> None:
    f = getattr(owner, name)

    @functools.wraps(f)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        t = time.perf_counter()
        try:
            return f(*args, **kwargs)
        finally:
            SECONDS[label] += time.perf_counter() - t
            CALLS[label] += 1

    setattr(owner, name, wrapper)


def main() -> int:
    path, steps = sys.argv[1], int(sys.argv[2])
    overrides = json.loads(sys.argv[3]) if len(sys.argv) > 3 else {}
    overrides = {
        "timesteps": steps,
        "out_dir": "runs/profile",
        "progress_bar": False,
        "checkpoint_freq": 0,
        **overrides,
    }
    config = load_config(path, overrides)
    for owner, name, label in PARTS:
        timed(owner, name, label)
    started = time.perf_counter()
    record = train(config)
    wall = time.perf_counter() - started
    print(
        f"{path}: {record['timesteps']} steps in {wall:.1f} s "
        f"({record['timesteps'] / wall:,.0f} env-steps/s, setup and saving included)"
    )
    print("| part | s | % of wall | calls |\n|---|---:|---:|---:|")
    for _, _, label in PARTS:
        if CALLS[label]:
            s = SECONDS[label]
            print(f"| {label.strip()} | {s:.2f} | {100 * s / wall:.1f} | {CALLS[label]} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
