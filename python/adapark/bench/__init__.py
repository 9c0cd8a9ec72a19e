"""``adapark bench``: learned vs heuristic K adaptation over scenarios × vehicles × seeds.

Planners (any can also be a path to an SB3 zip saved by ``adapark train``):

- ``static``: memberships of the Hyundai i20, Ki = 1 (the paper's Fig. 5 baseline);
- ``dimension-aware``: memberships from the car's L and W, Ki = 1;
- ``paper-adaptive``: the paper's algorithm, eq. (12) with ``DEFAULT_ETA``;
- ``tuned-eta``: the same with the best η of the sweep :data:`ETA_SWEEP` for each preset;
- ``tuned-adaptive``: initial K1..K3 and η tuned together for each preset (a grid of 18
  settings, :data:`GRID`, then a coordinate search; :mod:`~adapark.bench.tuning`);
  both tuned heuristics choose by success rate on tuning seeds of the randomised suite (never
  an evaluation seed; sizes between presets take the setting of the preset nearest in length),
  so that the heuristic gets its best chance;
- ``learned-eta``, ``learned-initial-k``, ``learned-delta-k``: the models shipped in
  ``adapark/models`` that learn the fuzzy planner's adaptation (η, the initial Ki, ΔK);
- ``rl-steer``: the shipped pure-RL baseline, a policy that steers the car itself (``steer``);
- ``learned-delta-k-planned``: the shipped ΔK model trained with the planned manoeuvre, the
  parking controller every episode runs (over random car sizes of the ``random`` suite's range,
  no time penalty in the reward);
- others: a model given as a path or ``NAME=PATH.zip``;
- ``oracle``: not a planner but an upper bound: per episode, in hindsight, the best of the
  :data:`GRID` settings and the heuristic rows (:mod:`~adapark.bench.oracle`); the report
  gives its headroom over the best heuristic per suite and vehicle class.

Suites: ``paper`` (the embedded scenarios, forward and reverse, every preset), ``random``
(generated scenarios from ``adapark._config.TRAIN_GENERATOR``, fixed seeds, every preset
plus random sizes from the training range) and ``held-out`` (a generator and vehicle sizes not
used in training: :data:`HELD_OUT_GENERATOR`, :data:`HELD_OUT_SIZES`); and suites of one's own
from files (``--suite-file``, :mod:`~adapark.bench.suite_file`).

Every episode, the tuning's and the oracle's included, runs the one parking controller, the
planned manoeuvre (the reactive controller was removed in v0.2.0); the report's ``notes`` name
the learned models trained with the reactive one, which see the planned manoeuvre only here.

Heuristic planners run every episode to its end in Rust (``run_to_end``); learned ones step
the native batch from Python with the policy's ``predict``. Every episode has a fixed seed:
the same command gives the same table, bit for bit.

The package holds one concept per module: :mod:`~adapark.bench.suites` (which episodes),
:mod:`~adapark.bench.planners` (the rows, resolved from names), :mod:`~adapark.bench.config`,
:mod:`~adapark.bench.episodes` (running a group under a planner),
:mod:`~adapark.bench.statistics`, :mod:`~adapark.bench.tuning` (the tuned heuristics),
:mod:`~adapark.bench.oracle` (the oracle and the headroom), :mod:`~adapark.bench.suite_file`,
:mod:`~adapark.bench.runner` (the job and its progress), :mod:`~adapark.bench.report`,
:mod:`~adapark.bench.plots` and :mod:`~adapark.bench.cli`; their public names are re-exported
here.
"""

from adapark.bench.cli import add_arguments, config_from_args, run_cli
from adapark.bench.config import BenchConfig
from adapark.bench.episodes import METRIC_FIELDS, episode_rows, run_group
from adapark.bench.groups import build_suites
from adapark.bench.oracle import grid_planners, headroom
from adapark.bench.planners import DEFAULT_PLANNERS, HEURISTICS, ORACLE, Planner, resolve_planners
from adapark.bench.plots import TRAJECTORY_CASES, write_plots
from adapark.bench.report import (
    TABLE_COLUMNS,
    headroom_table,
    markdown_report,
    markdown_table,
    summary_table,
    terminal_table,
    write_episodes_csv,
    write_outputs,
)
from adapark.bench.runner import run
from adapark.bench.statistics import aggregate, wilson
from adapark.bench.suite_file import SuiteFile, read_suite_file
from adapark.bench.suites import (
    HELD_OUT_GENERATOR,
    HELD_OUT_SEED0,
    HELD_OUT_SIZES,
    RANDOM_SEED0,
    RANDOM_SIZES,
    SIZE_CLASSES,
    SUITES,
    TUNING_SEED0,
    TUNING_SEED_SPAN,
    Group,
    preset_lengths,
    presets,
    random_sizes,
    size_class,
)
from adapark.bench.tuning import ETA_SWEEP, GRID, tune_eta, tune_initial_k

__all__ = [
    "DEFAULT_PLANNERS",
    "ETA_SWEEP",
    "GRID",
    "HELD_OUT_GENERATOR",
    "HELD_OUT_SEED0",
    "HELD_OUT_SIZES",
    "HEURISTICS",
    "METRIC_FIELDS",
    "ORACLE",
    "RANDOM_SEED0",
    "RANDOM_SIZES",
    "SIZE_CLASSES",
    "SUITES",
    "TABLE_COLUMNS",
    "TRAJECTORY_CASES",
    "TUNING_SEED0",
    "TUNING_SEED_SPAN",
    "BenchConfig",
    "Group",
    "Planner",
    "SuiteFile",
    "add_arguments",
    "aggregate",
    "build_suites",
    "config_from_args",
    "episode_rows",
    "grid_planners",
    "headroom",
    "headroom_table",
    "markdown_report",
    "markdown_table",
    "preset_lengths",
    "presets",
    "random_sizes",
    "read_suite_file",
    "resolve_planners",
    "run",
    "run_cli",
    "run_group",
    "size_class",
    "summary_table",
    "terminal_table",
    "tune_eta",
    "tune_initial_k",
    "wilson",
    "write_episodes_csv",
    "write_outputs",
    "write_plots",
]
