"""The command line of ``adapark bench``: its options and the run."""

from __future__ import annotations

import json
import math
import sys
from typing import Any

from adapark._adapark import InvalidConfigError
from adapark.bench.config import BenchConfig
from adapark.bench.planners import DEFAULT_PLANNERS
from adapark.bench.report import terminal_table
from adapark.bench.runner import run
from adapark.bench.suites import SUITES


def add_arguments(p: Any) -> None:
    """The options of ``adapark bench``."""
    p.add_argument(
        "--planners",
        default=",".join(DEFAULT_PLANNERS),
        help="comma-separated planners: names, paths to SB3 zips, NAME=PATH.zip "
        f"(default {','.join(DEFAULT_PLANNERS)}); a model's zip and VecNormalize pickle can run "
        "code when loaded: give only trusted files",
    )
    p.add_argument(
        "--suites",
        default=",".join(SUITES),
        help=f"comma-separated of {SUITES}, or 'none' (only the --suite-file suites)",
    )
    p.add_argument(
        "--suite-file",
        action="append",
        default=[],
        dest="suite_files",
        metavar="FILE",
        help="a suite of your own (JSON or TOML: generator, seeds, vehicles, directions; see "
        "adapark.bench.suite_file); repeatable",
    )
    p.add_argument("--episodes", type=int, help="seeds per preset and direction (default 50)")
    p.add_argument(
        "--random-vehicles",
        type=int,
        dest="random_vehicles",
        help="random sizes per direction (default 100)",
    )
    p.add_argument(
        "--tuning-episodes",
        type=int,
        dest="tuning_episodes",
        help="tuning seeds per preset and direction of tuned-eta and tuned-adaptive (default 100)",
    )
    p.add_argument("--seed", type=int, default=0, help="seed of the random vehicle sizes")
    p.add_argument("--sensor-noise", type=float, default=0.0, dest="sensor_noise")
    p.add_argument("--quick", action="store_true", help="a small version (under a minute)")
    p.add_argument("--out", default="bench-results", help="output directory")
    p.add_argument("--no-plots", action="store_true")
    p.add_argument("--no-progress", action="store_true")
    p.add_argument("--json", action="store_true", help="print the report as JSON")
    p.add_argument(
        "--ray",
        nargs="?",
        const="local",
        default=None,
        metavar="ADDRESS",
        help="run the episodes as Ray tasks: alone, on a local Ray instance; 'auto' or "
        "HOST:PORT joins a running cluster (needs the ray extra)",
    )
    p.add_argument(
        "--ray-cpus",
        type=int,
        default=None,
        dest="ray_cpus",
        help="CPUs of the local Ray instance that --ray alone starts (default: all)",
    )


def config_from_args(args: Any) -> BenchConfig:
    planners: list[str] = []
    extra: dict[str, str] = {}
    for entry in (e.strip() for e in args.planners.split(",")):
        if not entry:
            continue
        if "=" in entry:
            name, path = entry.split("=", 1)
            extra[name] = path
        else:
            planners.append(entry)
    if not planners and not extra:
        raise InvalidConfigError("--planners names no planner")
    kw: dict[str, Any] = {
        "planners": tuple(planners),
        "suites": ()
        if args.suites.strip() == "none"
        else tuple(s.strip() for s in args.suites.split(",") if s.strip()),
        "suite_files": tuple(args.suite_files),
        "seed": args.seed,
        "sensor_noise": args.sensor_noise,
        "out_dir": args.out,
        "plots": not args.no_plots,
        "progress": not args.no_progress,
        "extra": extra,
    }
    for k in ("episodes", "random_vehicles", "tuning_episodes"):
        v = getattr(args, k)
        if v is not None:
            if v < 1:
                raise InvalidConfigError(f"--{k.replace('_', '-')} must be >= 1, got {v}")
            kw[k] = v
    if not (math.isfinite(args.sensor_noise) and 0.0 <= args.sensor_noise < 1.0):
        raise InvalidConfigError(f"--sensor-noise must be in [0, 1) m, got {args.sensor_noise}")
    return BenchConfig.quick(**kw) if args.quick else BenchConfig(**kw)


def run_cli(args: Any) -> int:
    config = config_from_args(args)

    def log(msg: str) -> None:
        print(msg, file=sys.stderr)

    executor = None
    if args.ray is not None:
        from adapark.distributed import RayExecutor

        if args.ray_cpus is not None and args.ray_cpus < 1:
            raise InvalidConfigError(f"--ray-cpus must be >= 1, got {args.ray_cpus}")
        address = None if args.ray == "local" else args.ray
        executor = RayExecutor(address, num_cpus=args.ray_cpus)
        log(f"ray: {executor.cluster_cpus} CPUs ({args.ray if address else 'local instance'})")
    report = run(config, log, executor)
    if args.json:
        print(json.dumps(report))
    else:
        print(terminal_table(report))
    return 0
