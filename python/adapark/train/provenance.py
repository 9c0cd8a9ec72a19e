"""What a training run records beside its model (``NAME.json``, ``NAME.curve.csv``): the
config, the exact command, seed, commit, versions, machine, wall time and evaluation curve."""

from __future__ import annotations

import csv
import os
import platform
import shlex
import subprocess
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import stable_baselines3
import torch

from adapark import _adapark
from adapark.policy import MODEL_FORMAT
from adapark.train.config import TrainConfig, env_id, env_kwargs


def git_commit() -> str | None:
    """The commit of the package's checkout (``-dirty`` with uncommitted changes), or None."""
    here = Path(__file__).resolve().parent
    try:
        out = subprocess.run(
            ["git", "-C", str(here), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            timeout=10,
            check=True,
        )
        dirty = subprocess.run(
            ["git", "-C", str(here), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            timeout=10,
            check=True,
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return out.stdout.strip() + ("-dirty" if dirty.stdout.strip() else "")


def provenance(
    config: TrainConfig,
    *,
    hyperparams: dict[str, Any],
    command: Sequence[str] | None,
    commit: str | None,
    timesteps: int,
    wall_s: float,
    curve: list[dict[str, float]],
) -> dict[str, Any]:
    """The record of a finished run (``NAME.json``)."""
    return {
        "format": MODEL_FORMAT,
        "name": config.name,
        "kind": config.kind,
        "algo": config.algo,
        "env_id": env_id(config.kind),
        "env_kwargs": env_kwargs(config),
        "rescale_actions": config.rescale_actions,
        "frame_stack": config.frame_stack,
        "config": config.to_dict(),
        "hyperparams": hyperparams,
        "command": shlex.join(command) if command is not None else None,
        "seed": config.seed,
        "commit": commit,
        "timesteps": timesteps,
        "wall_time_s": round(wall_s, 1),
        "timesteps_per_s": round(timesteps / wall_s, 1) if wall_s > 0 else None,
        "torch_threads": config.torch_threads,
        "machine": {"cpus": os.cpu_count(), "platform": platform.platform()},
        "versions": {
            "adapark": _adapark.__version__,
            "stable_baselines3": stable_baselines3.__version__,
            "torch": torch.__version__,
            "python": platform.python_version(),
        },
        "curve": curve,
    }


def read_curve(npz: Path) -> list[dict[str, float]]:
    """EvalCallback's ``evaluations.npz`` as rows: timesteps, mean return, success rate (when
    the infos held ``is_success``) and the number of episodes of the evaluation."""
    if not npz.is_file():
        return []
    data = np.load(npz)
    rows = []
    for i, t in enumerate(data["timesteps"]):
        results = data["results"][i]
        row: dict[str, float] = {"timesteps": int(t), "mean_return": float(np.mean(results))}
        if "successes" in data and i < len(data["successes"]):
            row["success_rate"] = float(np.mean(data["successes"][i]))
        row["episodes"] = len(results)
        rows.append(row)
    return rows


def write_curve(path: Path, curve: list[dict[str, float]]) -> None:
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=["timesteps", "mean_return", "success_rate", "episodes"])
        w.writeheader()
        for row in curve:
            w.writerow(row)
