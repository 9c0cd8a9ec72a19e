"""The ``adapark`` command: ``bench``, ``train``, ``simulate``, ``scenarios``, ``vehicles``,
``speed``."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from typing import Any

from adapark import _adapark, _config, policy
from adapark._adapark import AdaparkError, InvalidVehicleError


def _vehicle(text: str) -> str | tuple[float, float]:
    """A preset name, ``L,W`` in metres, or a JSON object of vehicle fields."""
    if text.lstrip().startswith("{"):
        try:
            fields = json.loads(text)
        except json.JSONDecodeError as e:
            raise InvalidVehicleError(f"--vehicle {text!r}: not valid JSON: {e}") from None
        if not isinstance(fields, dict):
            raise InvalidVehicleError(f"--vehicle {text!r}: give a JSON object of vehicle fields")
        return _config.resolve_vehicle(fields).first
    if "," in text:
        parts = text.split(",")
        try:
            if len(parts) == 2:
                return float(parts[0]), float(parts[1])
        except ValueError:
            pass
        raise InvalidVehicleError(
            f"--vehicle {text!r}: give a preset name, L,W in metres or a JSON object of fields"
        )
    return text


def simulate_summary(args: argparse.Namespace) -> tuple[dict[str, Any], dict[str, Any]]:
    """Runs the episode of ``adapark simulate``; returns the JSON summary and the full result."""
    config = _config.episode_config(
        planner=args.planner,
        reverse=args.reverse,
        sensor_noise=args.sensor_noise,
        record_trace=True,
        config=None,
    )
    if args.eta is not None:
        config["planner"]["eta"] = [args.eta] * 3
    scenario = _config.resolve_scenario(args.scenario)
    result = _adapark.simulate(
        scenario.scenario,
        _vehicle(args.vehicle),
        json.dumps(config),
        args.seed,
        scenario.generator,
    )
    m, v = result["metrics"], result["vehicle"]
    summary = {
        "outcome": result["outcome"],
        "steps": m["steps"],
        "min_clearance_m": m["min_clearance_m"],
        "path_length_m": m["path_length_m"],
        "final_k": m["final_k"],
        "final_position_error_m": m["final_position_error_m"],
        "final_heading_error_rad": m["final_heading_error_rad"],
        "steering_effort_rad": m["steering_effort_rad"],
        "avoiding_ticks": m["avoiding_ticks"],
        "stalled": m["stalled"],
        "collided_with": m["collided_with"],
        "gear_changes": m["gear_changes"],
        "time_to_park_s": m["time_to_park_s"],
        "plans": m["plans"],
        "handover_s": m["handover_s"],
        "failure_phase": m["failure_phase"],
        "failure_cause": m["failure_cause"],
        "time_s": m["steps"] * config["dt_s"],
        "scenario": result["scenario"]["name"],
        "vehicle": {"name": v["name"], "length_m": v["length_m"], "width_m": v["width_m"]},
        "planner": args.planner,
        "eta": config["planner"]["eta"],
        "reverse": args.reverse,
        "seed": args.seed,
    }
    return summary, result


def _cmd_simulate(args: argparse.Namespace) -> int:
    summary, result = simulate_summary(args)
    if args.plot:
        from adapark.plot import plot_episode

        plot_episode(result, args.plot)
    if args.json:
        print(json.dumps(summary))
    else:
        k = ", ".join(f"{x:.3f}" for x in summary["final_k"])
        failure = (
            f" ({summary['failure_cause']} in the {summary['failure_phase']})"
            if summary["failure_phase"]
            else ""
        )
        print(
            f"{summary['scenario']} · {summary['vehicle']['name']} · {args.planner}"
            f"{' · reverse' if args.reverse else ''}: {summary['outcome']}{failure} after "
            f"{summary['steps']} ticks ({summary['time_s']:.2f} s), path "
            f"{summary['path_length_m']:.2f} m, min clearance {summary['min_clearance_m']:.3f} m, "
            f"final K [{k}]"
        )
        if args.plot:
            print(f"plot written to {args.plot}")
    return 0


def _cmd_scenarios(args: argparse.Namespace) -> int:
    rows = []
    for name in _adapark.scenario_names():
        s = json.loads(_adapark.scenario_json(name))
        rows.append(
            {"name": name, "description": s["description"], "obstacles": len(s["obstacles"])}
        )
    if args.json:
        print(json.dumps(rows))
    else:
        for r in rows:
            print(f"{r['name']:16} {r['obstacles']} obstacles  {r['description']}")
    return 0


def _cmd_vehicles(args: argparse.Namespace) -> int:
    presets = _adapark.vehicle_presets()
    if args.json:
        print(json.dumps(presets))
    else:
        for v in presets:
            print(
                f"{v['name']:12} L {v['length_m']:.3f} m  W {v['width_m']:.3f} m  "
                f"wheelbase {v['wheelbase_m']:.3f} m  {v['source']}"
            )
    return 0


def _cmd_speed(args: argparse.Namespace) -> int:
    import warnings

    from adapark import speed

    if not (args.seconds > 0):
        raise _config.InvalidConfigError(f"--seconds must be > 0, got {args.seconds}")
    if args.rounds < 1:
        raise _config.InvalidConfigError(f"--rounds must be >= 1, got {args.rounds}")

    def progress(label: str) -> None:
        if not args.json:
            print(f"measuring {label}...", file=sys.stderr, flush=True)

    with warnings.catch_warnings():
        # highway-env and the env checker warn about deprecations; they do not change speeds.
        warnings.simplefilter("ignore")
        report = speed.run(args.seconds, progress, rounds=args.rounds)
    if args.json:
        print(json.dumps(report))
    else:
        print(speed.table(report))
    return 0


def _cmd_bench(args: argparse.Namespace) -> int:
    from adapark import bench

    return bench.run_cli(args)


def _cmd_train(args: argparse.Namespace) -> int:
    try:
        from adapark import train
    except ImportError as e:
        raise _config.InvalidConfigError(
            f"adapark train needs stable-baselines3 ({e}): pip install 'adapark[sb3]'"
        ) from None
    return train.run_cli(args)


def parser() -> argparse.ArgumentParser:
    """The argument parser of ``adapark``."""
    p = argparse.ArgumentParser(
        prog="adapark",
        description="Parking simulator of the vehicle-size-adaptive fuzzy planner "
        "(Nakrani & Joshi, 2021).",
    )
    sub = p.add_subparsers(dest="command", required=True)
    from adapark import bench

    b = sub.add_parser(
        "bench", help="learned vs heuristic planners over scenarios × vehicles × seeds"
    )
    bench.add_arguments(b)
    b.set_defaults(run=_cmd_bench)
    t = sub.add_parser("train", help="train a stable-baselines3 agent (PPO or SAC)")
    _train_arguments(t)
    t.set_defaults(run=_cmd_train)
    s = sub.add_parser("simulate", help="run one episode under a planner")
    s.add_argument("--scenario", default="paper-static", help="embedded name, JSON file, 'random'")
    s.add_argument(
        "--vehicle",
        default="i20",
        help="preset name, L,W in metres, or a JSON object of vehicle fields, e.g. "
        """'{"width_m": 1.942, "wheelbase_m": 2.8, "rear_overhang_m": 0.929, """
        """"front_overhang_m": 0.96}' (fields left out from the nearest preset)""",
    )
    s.add_argument("--planner", choices=_config.PLANNER_VARIANTS, default="adaptive")
    s.add_argument("--eta", type=float, default=None, help="η of eq. (12), m² (all groups)")
    s.add_argument("--seed", type=int, default=0)
    s.add_argument("--reverse", action="store_true", help="reverse parking")
    s.add_argument("--sensor-noise", type=float, default=0.0, help="range noise std, m")
    s.add_argument("--json", action="store_true", help="print one JSON object")
    s.add_argument("--plot", metavar="FILE.png", help="draw the path, footprints and K traces")
    s.set_defaults(run=_cmd_simulate)
    for name, fn, text in (
        ("scenarios", _cmd_scenarios, "list the embedded scenarios"),
        ("vehicles", _cmd_vehicles, "list the vehicle presets"),
    ):
        c = sub.add_parser(name, help=text)
        c.add_argument("--json", action="store_true")
        c.set_defaults(run=fn)
    sp = sub.add_parser("speed", help="env-steps per second of this machine, single and vectorised")
    sp.add_argument("--json", action="store_true", help="print one JSON object")
    sp.add_argument(
        "--seconds",
        type=float,
        default=2.0,
        help="wall time per configuration and round (default 2)",
    )
    sp.add_argument(
        "--rounds",
        type=int,
        default=1,
        help="measure everything this many times; report medians (default 1)",
    )
    sp.set_defaults(run=_cmd_speed)
    return p


def _train_arguments(p: argparse.ArgumentParser) -> None:
    """The options of ``adapark train`` (see :class:`adapark.train.TrainConfig`)."""
    p.add_argument("--config", help="JSON or TOML file of TrainConfig fields (training/*.json)")
    p.add_argument("--name", help="run name (model file stem)")
    p.add_argument("--kind", choices=tuple(policy.KINDS), help="what the agent controls")
    p.add_argument("--algo", choices=("ppo", "sac"))
    p.add_argument("--timesteps", type=int, help="environment steps")
    p.add_argument("--num-envs", type=int, dest="num_envs", help="training lanes in all")
    p.add_argument("--seed", type=int)
    p.add_argument("--torch-threads", type=int, dest="torch_threads", help="default 1")
    p.add_argument("--eval-freq", type=int, dest="eval_freq", help="steps between evaluations")
    p.add_argument(
        "--n-eval-episodes",
        type=int,
        dest="n_eval_episodes",
        help="episodes per evaluation, the same ones each time (default 512)",
    )
    p.add_argument(
        "--reward",
        choices=("shaped", "success"),
        help="reward preset (default: the env's, shaped for Parking-v0, success for InitialK-v0)",
    )
    p.add_argument(
        "--frame-stack",
        type=int,
        dest="frame_stack",
        help="observations the agent sees at once, the current one last (default 1)",
    )
    p.add_argument("--checkpoint-freq", type=int, dest="checkpoint_freq")
    p.add_argument("--out", dest="out_dir", help="directory of the run's files")
    p.add_argument("--no-progress", dest="progress_bar", action="store_const", const=False)
    p.add_argument(
        "--backend",
        choices=("sb3", "rllib"),
        default="sb3",
        help="sb3 (default) or rllib: RLlib's PPO on the native vector env (needs the ray extra)",
    )
    p.add_argument(
        "--sweep",
        metavar="FILE",
        help="a Ray Tune sweep of the sb3 trainer over the grid of FILE (JSON/TOML; see "
        "adapark.distributed.sweep); writes a table of the trials' evaluation success",
    )
    p.add_argument(
        "--ray",
        metavar="ADDRESS",
        help="Ray cluster of --backend rllib and --sweep: 'auto' or HOST:PORT (default: a local "
        "instance); of --seeds: 'local' (a new local instance), 'auto' or HOST:PORT (without "
        "--ray the seeds run in local processes)",
    )
    p.add_argument(
        "--seeds",
        metavar="SEEDS",
        help="train every seed of FIRST-LAST or a list (0-4, 0,2,5), bench each on the "
        "validation suite and the reported suites, write OUT/seeds.json and seeds.md (each "
        "seed, mean, spread) and keep the seed best on validation as OUT/NAME.*",
    )
    p.add_argument(
        "--jobs",
        type=int,
        help="seeds trained at once in local processes (default: one per torch thread's "
        "worth of cores, at most the seeds)",
    )
    p.add_argument(
        "--validation",
        metavar="FILE",
        help="suite file that chooses among the seeds (default docs/suites/validation.json)",
    )
    p.add_argument(
        "--report-suites",
        dest="report_suites",
        metavar="SUITES",
        help="built-in bench suites reported for each seed, comma-separated, or 'none' "
        "(default held-out)",
    )
    p.add_argument(
        "--report-suite-file",
        dest="report_suite_files",
        action="append",
        metavar="FILE",
        help="suite file reported for each seed, repeatable (default docs/suites/unseen.json)",
    )


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the console script."""
    argv = list(sys.argv[1:] if argv is None else argv)
    args = parser().parse_args(argv)
    args.argv = argv
    try:
        return int(args.run(args))
    except AdaparkError as e:
        print(f"adapark: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
