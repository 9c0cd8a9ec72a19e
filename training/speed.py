"""Training speed of recipes, side by side in one run (issue 24's measurement).

    python training/speed.py --out runs/speed \\
        --variant fast=training/delta_k_ppo_planned_sizes_notime.json@500000 \\
        --variant today=training/delta_k_ppo_planned_sizes_notime_shipped.json@1000000

For each variant (a train config file, optionally with ``+{JSON overrides}``): the same lanes
stepped alone with random actions (before and after training), a training run with a
checkpoint every ``--every`` env-steps (:class:`adapark.train.speed.TimedCheckpoints`), then
every checkpoint benched on the validation suite (``adapark bench``), so that each variant
gets its wall time to the shipped model's validation rate (measured in the same run). Also a
float32 matmul benchmark on one torch thread (the compute limit). Writes ``speed.json`` and
``speed.md`` into ``--out`` and prints the table. See docs/experiments/training-speed.md.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any

import torch
from adapark.policy import shipped_model
from adapark.train import load_config, train
from adapark.train.evaluate import VALIDATION_SUITE, success_rates, suite_path
from adapark.train.speed import (
    TimedCheckpoints,
    env_alone,
    eval_success,
    hyperparams,
    learner_flops_per_step,
    matmul_gflops,
    timed_evaluations,
)


def log(msg: str) -> None:
    print(f"[{time.strftime('%H:%M:%S')}] {msg}", file=sys.stderr, flush=True)


def variant_config(spec: str, out: Path, timesteps: int | None) -> tuple[str, Any, int | None]:
    """``NAME=FILE[+JSON][@EVERY]``: the variant's name, config and checkpoint spacing."""
    name, _, rest = spec.partition("=")
    rest, at, every = rest.partition("@")
    path, _, extra = rest.partition("+")
    overrides = json.loads(extra) if extra else {}
    overrides.update(
        {"out_dir": str(out / name), "name": name, "progress_bar": False, "checkpoint_freq": 0}
    )
    if timesteps is not None:
        overrides["timesteps"] = timesteps
    return name, load_config(path, overrides), int(every) if at else None


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--variant", action="append", required=True, metavar="NAME=FILE[+JSON][@EVERY]")
    p.add_argument("--every", type=int, default=500_000, help="env-steps between checkpoints")
    p.add_argument("--timesteps", type=int, help="override every variant's timesteps")
    p.add_argument("--env-steps", type=int, default=300_000, help="env-steps of env alone")
    p.add_argument("--validation", default=VALIDATION_SUITE)
    p.add_argument("--no-validation", action="store_true", help="skip the validation benches")
    p.add_argument("--out", default="runs/speed")
    args = p.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    validation = suite_path(args.validation, "--validation")
    torch.set_num_threads(1)
    result: dict[str, Any] = {"started": time.strftime("%Y-%m-%d %H:%M:%S UTC", time.gmtime())}
    from adapark.speed import machine

    result["machine"] = machine()
    log("shipped model on the validation suite")
    shipped = (
        {"parked": 0.0}
        if args.no_validation
        else success_rates(
            {"shipped": shipped_model("learned-delta-k-planned")},
            suite_files=[validation],
            out_dir=out / "bench-shipped",
        )["shipped"]["validation"]
    )
    result["target"] = shipped
    first = variant_config(args.variant[0], out, None)[1]
    log("shipped model on the evaluation episodes")
    result["target_eval"] = eval_success(shipped_model("learned-delta-k-planned"), first)
    result["variants"] = {}
    for spec in args.variant:
        name, config, every = variant_config(spec, out, args.timesteps)
        hyper = hyperparams(config)
        row: dict[str, Any] = {"config": config.to_dict(), "hyperparams": hyper}
        log(f"{name}: matmul limit")
        batch = int(hyper.get("batch_size", 64))
        row["matmul_gflops_batch"] = matmul_gflops(batch)
        row["matmul_gflops_square"] = matmul_gflops(512, 512, 512)
        log(f"{name}: env alone")
        before = env_alone(config, args.env_steps)
        log(f"{name}: training {config.timesteps} steps")
        timed = TimedCheckpoints(out / name / "timed", every or args.every, config)
        with timed_evaluations() as evaluations:
            record = train(config, command=sys.argv, callbacks=[timed])
        after = env_alone(config, args.env_steps)
        env_rate = (before["env_steps_per_s"] + after["env_steps_per_s"]) / 2
        learning_s = record["wall_time_s"] - evaluations["seconds"]
        row.update(
            {
                "env_alone_steps_per_s": [before["env_steps_per_s"], after["env_steps_per_s"]],
                "train_steps_per_s": record["timesteps_per_s"],
                "train_wall_s": record["wall_time_s"],
                "timesteps": record["timesteps"],
                "train_vs_env": record["timesteps_per_s"] / env_rate,
                "eval_s": evaluations["seconds"],
                "evaluations": evaluations["evaluations"],
                "train_steps_per_s_without_eval": record["timesteps"] / learning_s,
                "train_vs_env_without_eval": record["timesteps"] / learning_s / env_rate,
                "curve": record["curve"],
                "checkpoints": timed.rows,
            }
        )
        flops = learner_flops_per_step(timed.model.policy, int(hyper.get("n_epochs", 10)))
        row["learner_flops_per_step"] = flops
        row["learner_gflops"] = flops * record["timesteps_per_s"] / 1e9
        row["learner_vs_matmul_batch"] = row["learner_gflops"] / row["matmul_gflops_batch"]
        log(f"{name}: {len(timed.rows)} checkpoints on the evaluation episodes")
        for r in timed.rows:
            r["eval"] = eval_success(r["path"], config)
        reached = [r for r in timed.rows if r["eval"] >= result["target_eval"]]
        row["wall_s_to_target_eval"] = reached[0]["wall_s"] if reached else None
        row["steps_to_target_eval"] = reached[0]["timesteps"] if reached else None
        if not args.no_validation:
            log(f"{name}: benching {len(timed.rows)} checkpoints on the validation suite")
            rates = success_rates(
                {f"step_{r['timesteps']}": r["path"] for r in timed.rows},
                suite_files=[validation],
                out_dir=out / name / "bench",
            )
            for r in timed.rows:
                r["validation"] = rates[f"step_{r['timesteps']}"]["validation"]["parked"]
            reached = [r for r in timed.rows if r["validation"] >= shipped["parked"]]
            row["wall_s_to_target"] = reached[0]["wall_s"] if reached else None
            row["steps_to_target"] = reached[0]["timesteps"] if reached else None
        result["variants"][name] = row
        (out / "speed.json").write_text(json.dumps(result, indent=1) + "\n")
    table = markdown(result)
    (out / "speed.md").write_text(table + "\n")
    print(table)
    return 0


def _to(r: dict[str, Any], key: str) -> str:
    wall, steps = r.get(f"wall_s_to_{key}"), r.get(f"steps_to_{key}")
    return "not reached" if wall is None else f"{wall:,.0f} s ({steps / 1e6:.2f} M steps)"


def markdown(result: dict[str, Any]) -> str:
    target = 100 * result["target"]["parked"]
    lines = [
        f"targets, the shipped model in this run: validation suite {target:.1f} %, the run's "
        f"evaluation episodes {100 * result['target_eval']:.1f} %",
        "",
        "| variant | wall s | evaluations: n, s | train env-steps/s | env alone env-steps/s | "
        "train / env | without the evaluations | learner GFLOP/s | "
        "matmul GFLOP/s (batch, 1 thread) | learner / matmul | "
        "wall to eval target | wall to validation target | eval % at the end |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for name, r in result["variants"].items():
        env = sum(r["env_alone_steps_per_s"]) / 2
        lines.append(
            f"| {name} | {r['train_wall_s']:,.0f} | {r['evaluations']}, {r['eval_s']:.0f} | "
            f"{r['train_steps_per_s']:,.0f} | {env:,.0f} | "
            f"{100 * r['train_vs_env']:.1f} % | {100 * r['train_vs_env_without_eval']:.1f} % | "
            f"{r['learner_gflops']:.2f} | "
            f"{r['matmul_gflops_batch']:.1f} | {100 * r['learner_vs_matmul_batch']:.1f} % | "
            f"{_to(r, 'target_eval')} | {_to(r, 'target')} | "
            f"{100 * r['checkpoints'][-1]['eval']:.1f} |"
        )
    lines.append("")
    for name, r in result["variants"].items():
        curve = ", ".join(
            f"{c['timesteps'] / 1e6:.2f}M {c['wall_s']:.0f}s {100 * c['eval']:.1f}"
            + (f" / {100 * c['validation']:.1f}" if "validation" in c else "")
            for c in r["checkpoints"]
        )
        lines.append(f"- {name}: by checkpoint (steps, wall, eval % / validation %): {curve}")
    return "\n".join(lines)


if __name__ == "__main__":
    sys.exit(main())
