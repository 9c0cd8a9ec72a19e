"""``adapark train`` from the command line (its options are in :mod:`adapark.cli`)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from adapark.train.config import load_config
from adapark.train.loop import train


def run_cli(args: argparse.Namespace) -> int:
    """``adapark train``: trains and prints where the model went."""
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
            "checkpoint_freq",
            "out_dir",
            "progress_bar",
        )
    }
    config = load_config(args.config, overrides)
    provenance = train(config, command=["adapark", *getattr(args, "argv", sys.argv[1:])])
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
