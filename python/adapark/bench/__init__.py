"""``adapark bench``: learned vs heuristic K adaptation over scenarios × vehicles × seeds.

Planners (any can also be a path to an SB3 zip saved by ``adapark train``):

- ``static``: memberships of the Hyundai i20, Ki = 1 (the paper's Fig. 5 baseline);
- ``dimension-aware``: memberships from the car's L and W, Ki = 1;
- ``paper-adaptive``: the paper's algorithm, eq. (12) with ``DEFAULT_ETA``;
- ``tuned-adaptive``: the same with the best η of the sweep :data:`ETA_SWEEP` for each
  preset, chosen by success rate on tuning seeds of the randomised suite (never the
  evaluation seeds; sizes between presets take the η of the preset nearest in length), so
  the heuristic gets its best chance;
- ``learned-eta``, ``learned-initial-k``: the models shipped in ``adapark/models`` (or given);
- ``rl-steer`` and others: a model given as ``NAME=PATH.zip``.

Suites: ``paper`` (the embedded scenarios, forward and reverse, every preset), ``random``
(generated scenarios from ``adapark._config.TRAIN_GENERATOR``, fixed seeds, every preset
plus random sizes from the training range) and ``held-out`` (a generator and vehicle sizes not
used in training: :data:`HELD_OUT_GENERATOR`, :data:`HELD_OUT_SIZES`).

Heuristic planners run every episode to its end in Rust (``run_to_end``); learned ones step
the native batch from Python with the policy's ``predict``. Every episode has a fixed seed:
the same command gives the same table, bit for bit.

The package holds one concept per module: :mod:`~adapark.bench.suites` (which episodes),
:mod:`~adapark.bench.planners` (the rows, resolved from names), :mod:`~adapark.bench.config`,
:mod:`~adapark.bench.episodes` (running a group under a planner),
:mod:`~adapark.bench.statistics`, :mod:`~adapark.bench.tuning` (the η sweep),
:mod:`~adapark.bench.runner` (the job and its progress), :mod:`~adapark.bench.report`,
:mod:`~adapark.bench.plots` and :mod:`~adapark.bench.cli`; their public names are re-exported
here.
"""

from adapark.bench.cli import add_arguments, config_from_args, run_cli
from adapark.bench.config import BenchConfig
from adapark.bench.episodes import METRIC_FIELDS, episode_rows, run_group
from adapark.bench.planners import DEFAULT_PLANNERS, HEURISTICS, Planner, resolve_planners
from adapark.bench.plots import TRAJECTORY_CASES, write_plots
from adapark.bench.report import (
    TABLE_COLUMNS,
    markdown_report,
    markdown_table,
    summary_table,
    terminal_table,
    write_episodes_csv,
    write_outputs,
)
from adapark.bench.runner import run
from adapark.bench.statistics import aggregate, wilson
from adapark.bench.suites import (
    HELD_OUT_GENERATOR,
    HELD_OUT_SEED0,
    HELD_OUT_SIZES,
    RANDOM_SEED0,
    RANDOM_SIZES,
    SIZE_CLASSES,
    SUITES,
    TUNING_SEED0,
    Group,
    build_suites,
    preset_lengths,
    presets,
    random_sizes,
    size_class,
)
from adapark.bench.tuning import ETA_SWEEP, tune_eta

__all__ = [
    "DEFAULT_PLANNERS",
    "ETA_SWEEP",
    "HELD_OUT_GENERATOR",
    "HELD_OUT_SEED0",
    "HELD_OUT_SIZES",
    "HEURISTICS",
    "METRIC_FIELDS",
    "RANDOM_SEED0",
    "RANDOM_SIZES",
    "SIZE_CLASSES",
    "SUITES",
    "TABLE_COLUMNS",
    "TRAJECTORY_CASES",
    "TUNING_SEED0",
    "BenchConfig",
    "Group",
    "Planner",
    "add_arguments",
    "aggregate",
    "build_suites",
    "config_from_args",
    "episode_rows",
    "markdown_report",
    "markdown_table",
    "preset_lengths",
    "presets",
    "random_sizes",
    "resolve_planners",
    "run",
    "run_cli",
    "run_group",
    "size_class",
    "summary_table",
    "terminal_table",
    "tune_eta",
    "wilson",
    "write_episodes_csv",
    "write_outputs",
    "write_plots",
]
