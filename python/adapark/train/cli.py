"""``adapark train`` from the command line (its options are in :mod:`adapark.cli`)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from adapark._adapark import InvalidConfigError
from adapark.bench.suites import SUITES
from adapark.train.config import TrainConfig, load_config
from adapark.train.loop import train

#: Options of ``--seeds`` only (argparse destination -> flag).
SEEDS_ONLY = {
    "jobs": "--jobs",
    "validation": "--validation",
    "report_suites": "--report-suites",
    "report_suite_files": "--report-suite-file",
}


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
    if getattr(args, "seeds", None) is not None:
        return _run_seeds(args, config, backend, address, command)
    for dest, flag in SEEDS_ONLY.items():
        if getattr(args, dest, None) is not None:
            raise InvalidConfigError(f"{flag} applies to --seeds only")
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
        raise InvalidConfigError("--ray applies to --backend rllib, --sweep and --seeds only")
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


def _run_seeds(
    args: argparse.Namespace,
    config: TrainConfig,
    backend: str,
    address: str | None,
    command: list[str],
) -> int:
    """``adapark train --seeds``: :func:`adapark.train.seeds.run_seeds`, its table printed."""
    from adapark.train.evaluate import UNSEEN_SUITE, VALIDATION_SUITE, suite_path
    from adapark.train.seeds import default_jobs, markdown, parse_seeds, run_seeds

    seeds = parse_seeds(args.seeds)
    if backend != "sb3":
        raise InvalidConfigError("--seeds trains with the sb3 backend: leave out --backend")
    if getattr(args, "seed", None) is not None:
        raise InvalidConfigError("--seeds sets the seed of each run: leave out --seed")
    jobs = args.jobs if args.jobs is not None else default_jobs(len(seeds), config.torch_threads)
    if jobs < 1:
        raise InvalidConfigError(f"--jobs must be >= 1, got {jobs}")
    validation = suite_path(args.validation or VALIDATION_SUITE, "--validation")
    files = args.report_suite_files
    files = [UNSEEN_SUITE] if files is None else files
    report_files = [suite_path(f, "--report-suite-file") for f in files]
    text = "held-out" if args.report_suites is None else args.report_suites
    suites = [] if text.strip() == "none" else [s.strip() for s in text.split(",") if s.strip()]
    unknown = [s for s in suites if s not in SUITES]
    if unknown:
        raise InvalidConfigError(f"--report-suites: unknown {unknown}; choose from {SUITES}")
    table = run_seeds(
        config,
        seeds,
        validation=validation,
        suites=suites,
        suite_files=report_files,
        jobs=jobs,
        ray_address=address,
        command=command,
        log=lambda msg: print(msg, file=sys.stderr),
    )
    print(markdown(table))
    print(f"table: {Path(config.out_dir) / 'seeds.json'}, seeds.md")
    return 0
