"""Evaluate planners against the paper's baselines on a handful of episodes; print a table.

    python examples/evaluate.py                                  # baselines + shipped model
    python examples/evaluate.py --model runs/example/ppo_eta.zip # and a model you trained
    python examples/evaluate.py --episodes 2                     # fewer episodes per case

Every planner has the same ``predict(obs, state)`` interface and names the env keywords it
needs (``env_kwargs``), so one loop serves baselines and trained models (the state is None but
for a model trained with ``frame_stack``: its last observations). The cases are the paper's
scenarios with the two cars of the paper; add your own to ``CASES``. ``adapark bench`` is the
full benchmark (thousands of episodes, confidence intervals, plots).

The learned planners need the sb3 extra: ``pip install "adapark[sb3]"``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import gymnasium as gym
import numpy as np
from adapark.baselines import DimensionAwarePlanner, PaperAdaptivePlanner, StaticPlanner
from adapark.policy import load_policy, shipped_model

#: (scenario, vehicle, reverse): the paper's Figs. 5-7 and 9 situations, then random ones.
CASES = [
    ("paper-static", "i20", False),
    ("paper-static", "range-rover", True),
    ("paper-narrow", "range-rover", False),
    ("random", "random", False),
    ("random", "random", True),
]


def run_episode(policy, scenario, vehicle, reverse, seed):
    kwargs = dict(policy.env_kwargs, scenario=scenario, vehicle=vehicle, reverse=reverse)
    env = gym.make("adapark/Parking-v0", **kwargs)
    obs, info = env.reset(seed=seed)
    done = False
    state = None  # a frame-stacked model's last observations (None: the episode starts)
    while not done:
        action, state = policy.predict(obs, state=state, deterministic=True)
        obs, _reward, terminated, truncated, info = env.step(action)
        done = terminated or truncated
    env.close()
    return info["outcome"], info["metrics"]


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--model", action="append", default=[], help="a NAME.zip (repeatable)")
    p.add_argument("--episodes", type=int, default=4, help="seeds per case (random cases)")
    p.add_argument("--no-shipped", action="store_true", help="leave out the shipped model")
    args = p.parse_args()

    planners = {
        "static": StaticPlanner(),
        "dimension-aware": DimensionAwarePlanner(),
        "paper-adaptive": PaperAdaptivePlanner(),
    }
    shipped = shipped_model("learned-eta")
    if shipped is not None and not args.no_shipped:
        planners["learned-eta"] = load_policy(shipped)
    for path in args.model:
        planners[Path(path).stem] = load_policy(path)

    print(f"{'planner':<24} {'parked':>7} {'collision':>9} {'timeout':>7} {'clearance m':>11}")
    for name, policy in planners.items():
        outcomes, clearances = [], []
        for scenario, vehicle, reverse in CASES:
            # The embedded scenarios are fixed: one episode each; random ones get several seeds.
            seeds = range(args.episodes) if scenario == "random" else [0]
            for seed in seeds:
                outcome, metrics = run_episode(policy, scenario, vehicle, reverse, seed)
                outcomes.append(outcome)
                clearances.append(metrics["min_clearance_m"])
        n = len(outcomes)
        share = {k: 100.0 * outcomes.count(k) / n for k in ("parked", "collision", "timeout")}
        print(
            f"{name:<24} {share['parked']:>6.0f}% {share['collision']:>8.0f}% "
            f"{share['timeout']:>6.0f}% {np.median(clearances):>11.3f}"
        )
    print(f"({n} episodes per planner; clearance: median of the episodes' minimum)")


if __name__ == "__main__":
    main()
