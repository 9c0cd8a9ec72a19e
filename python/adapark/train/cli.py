"""``adapark train`` from the command line (its options are in :mod:`adapark.cli`)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from adapark._adapark import InvalidConfigError
from adapark.train.config import load_config
from adapark.train.loop import train


def run_cli(args: argparse.Namespace) -> int:
    """``adapark train``: trains and prints where the model went (or runs a sweep)."""
    command = ["adapark", *getattr(args, "argv", sys.argv[1:])]
    backend = getattr(args, "backend", "sb3")
    address = getattr(args, "ray", None)
    if getattr(args, "sweep", None):
        if backend != "sb3" or args.config:
            raise InvalidConfigError(
                "--sweep runs the sb3 trainer from the sweep file's own config: "
                "leave out --backend and --config"
            )
        from adapark.distributed.sweep import run_sweep

        rows = run_sweep(args.sweep, address)
        for row in rows:
            print(" ".join(f"{k}={v}" for k, v in row.items()))
        return 0
    overrides = {
        k: getattr(args, k)
        for k in (
            "name",
            "kind",
            "algo",
            "timesteps",
            "num_envs",
            "seed",
            "torch_threads",
            "eval_freq",
            "n_eval_episodes",
            "reward",
            "frame_stack",
            "checkpoint_freq",
            "out_dir",
            "progress_bar",
        )
    }
    config = load_config(args.config, overrides)
    if backend == "rllib":
        from adapark.distributed.rllib import train_rllib

        prov = train_rllib(config, address, command)
        last = prov["curve"][-1] if prov["curve"] else {}
        print(
            f"trained rllib ppo ({config.kind}) for {prov['timesteps']} steps in "
            f"{prov['wall_time_s']:.0f} s: {prov['checkpoint']}"
            + (f"; last evaluation: success {last['success_rate']:.2f}" if last else "")
        )
        return 0
    if address is not None:
        raise InvalidConfigError("--ray applies to --backend rllib and --sweep only")
    provenance = train(config, command=command)
    stem = Path(config.out_dir) / config.name
    last = provenance["curve"][-1] if provenance["curve"] else {}
    print(
        f"trained {config.algo} ({config.kind}) for {provenance['timesteps']} steps in "
        f"{provenance['wall_time_s']:.0f} s ({provenance['timesteps_per_s']} steps/s): "
        f"{stem}.zip"
        + (
            f"; last evaluation: success {last['success_rate']:.2f}"
            if "success_rate" in last
            else ""
        )
    )
    return 0
