"""Train PPO (stable-baselines3) to choose η of eq. (12) each step, on the native vector env.

    python examples/train_ppo.py                      # 200k steps, about a minute on 2 cores
    python examples/train_ppo.py --timesteps 4096     # a smoke run
    python examples/evaluate.py --model runs/example/ppo_eta.zip

All lanes of ``adapark.sb3.ParkingVecEnv`` are stepped by one Rust call. The agent acts in
[-1, 1]³, mapped onto the env's η box, and sees observations normalised by ``VecNormalize``.
The model is saved as the three files ``adapark.policy.load_policy`` reads: ``NAME.zip``,
``NAME.vecnormalize.pkl`` and ``NAME.json`` (what the model controls and how its actions are
scaled). ``adapark train --config training/eta_ppo.json`` is the full-size version of this.

Needs the sb3 extra: ``pip install "adapark[sb3]"``.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch
from adapark.sb3 import ParkingVecEnv
from stable_baselines3 import PPO
from stable_baselines3.common.vec_env import VecEnvWrapper, VecMonitor, VecNormalize

#: Keywords of ``adapark/Parking-v0`` the model is trained (and later evaluated) under.
ENV_KWARGS = {"action_mode": "eta", "ticks_per_step": 4}


class UnitActions(VecEnvWrapper):
    """The agent acts in [-1, 1]^n; actions are mapped affinely onto the env's box."""

    def __init__(self, venv):
        self.low, self.high = venv.action_space.low, venv.action_space.high
        unit = gym.spaces.Box(-1.0, 1.0, shape=venv.action_space.shape, dtype=np.float32)
        super().__init__(venv, action_space=unit)

    def reset(self):
        return self.venv.reset()

    def step_async(self, actions):
        a = np.clip(actions, -1.0, 1.0)
        self.venv.step_async(self.low + (a + 1.0) * 0.5 * (self.high - self.low))

    def step_wait(self):
        return self.venv.step_wait()


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--timesteps", type=int, default=200_000, help="env-steps in total")
    p.add_argument("--num-envs", type=int, default=32, help="lanes of the native vector env")
    p.add_argument("--out", type=Path, default=Path("runs/example"), help="output directory")
    p.add_argument("--name", default="ppo_eta")
    p.add_argument("--seed", type=int, default=0)
    args = p.parse_args()
    torch.set_num_threads(1)  # small networks: more threads only contend with the Rust lanes

    # Generated scenarios (a new one each episode, drawn from the seed), every vehicle preset.
    venv = ParkingVecEnv(args.num_envs, scenario="random", vehicle="random", **ENV_KWARGS)
    venv = VecNormalize(VecMonitor(UnitActions(venv)), norm_reward=True)
    venv.seed(args.seed)
    n_steps = max(64, min(512, args.timesteps // args.num_envs))  # per lane and update
    model = PPO("MlpPolicy", venv, n_steps=n_steps, batch_size=256, seed=args.seed, verbose=0)
    model.learn(total_timesteps=args.timesteps)

    args.out.mkdir(parents=True, exist_ok=True)
    stem = args.out / args.name
    model.save(f"{stem}.zip")
    venv.save(f"{stem}.vecnormalize.pkl")
    meta = {
        "format": "adapark-model/2",
        "name": args.name,
        "kind": "eta",
        "algo": "ppo",
        "env_id": "adapark/Parking-v0",
        "env_kwargs": ENV_KWARGS,
        "rescale_actions": True,
        "timesteps": int(model.num_timesteps),
        "seed": args.seed,
    }
    Path(f"{stem}.json").write_text(json.dumps(meta, indent=2) + "\n")
    episodes = [e["r"] for e in model.ep_info_buffer]
    mean = f"{np.mean(episodes):.2f}" if episodes else "n/a"
    print(f"trained {model.num_timesteps} steps; mean episode return (last 100): {mean}")
    print(f"saved {stem}.zip, .vecnormalize.pkl, .json")
    venv.close()


if __name__ == "__main__":
    main()
