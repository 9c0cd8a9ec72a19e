"""The tuned heuristics: ``tuned-eta`` (an η sweep) and ``tuned-adaptive`` (initial K and η
together), each per preset, on tuning seeds of the randomised suite.

Both choose by success rate on tuning seeds (:data:`~adapark.bench.suites.TUNING_SEED0` on, a
range no evaluation suite may use), so that the heuristic gets its best chance without seeing
an evaluation episode. Sizes between presets take the setting of the preset nearest in length.

``tuned-adaptive``'s optimiser is a grid and then a coordinate search, not CMA-ES or CEM: the
objective is a count of parked episodes on 2 × ``tuning_episodes`` episodes per preset (200 by
default, a resolution of half a point), flat in most directions and noisy, over a bounded box of
four dimensions (K1, K2, K3 and a shared η). A grid of the 18 settings of :data:`GRID` (a
shared K × η, the range where the issue measured the leverage) finds the basin with no
randomness; :data:`REFINE_STEPS` rounds of single-coordinate moves from there (each Ki up or
down by a factor, η up or down by a step) then let the three groups differ. Choices follow the
one-standard-error rule on paired outcomes (:func:`_pick`, :func:`_clearly_better`): with 50
settings ranked on 80 episodes per preset, the first version of this search took extreme
settings on lucky draws (the i20 at K = 0.5 parked 97 % of its tuning episodes and 85 % of the
evaluation's, against 98 % at K = 1). Budget:
``len(GRID) + len(REFINE_STEPS) * 8`` = 34 settings per preset, all presets evaluated together,
so 34 × 14 × ``tuning_episodes`` episodes (47,600 by default, about a minute on two cores). A
population method would need several times that budget before its step size adapts on a
signal this flat, and its samples would need a seeded generator where the grid needs none; the
grid's table is also the report's answer to "how much does each setting matter".
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

from adapark._adapark import DEFAULT_ETA, DEFAULT_ETA_MAX, INITIAL_K_RANGE, InvalidConfigError
from adapark.bench.config import BenchConfig
from adapark.bench.jobs import Job, PortablePlanner, make_jobs, run_job
from adapark.bench.suites import TUNING_SEED0, TUNING_SEED_SPAN, Group, presets

if TYPE_CHECKING:
    from adapark.distributed import Executor

#: η of the sweep behind ``tuned-eta``, m² (multiples of DEFAULT_ETA, and 0).
ETA_SWEEP = tuple(round(f * DEFAULT_ETA, 6) for f in (0.0, 0.25, 0.5, 1.0, 2.0, 3.0, 5.0))

#: The shared initial K and the η of :data:`GRID`: 6 × 3 = 18 settings, K = 1 with η = 0
#: (dimension-aware) and η = DEFAULT_ETA (paper-adaptive) among them.
K_GRID = (0.35, 0.5, 0.7, 0.85, 1.0, 1.25)
ETA_GRID = (0.0, DEFAULT_ETA, DEFAULT_ETA_MAX)
#: ``(K1, K2, K3, η1, η2, η3)`` of the grid: the first stage of ``tuned-adaptive`` and the
#: settings the oracle chooses from.
GRID: tuple[tuple[float, ...], ...] = tuple((k, k, k, e, e, e) for k in K_GRID for e in ETA_GRID)
#: Rounds of the coordinate search after the grid: (relative step of a Ki, step of η in m²).
REFINE_STEPS = ((0.2, 0.002), (0.1, 0.001))
#: Moves per round: each Ki up and down, η up and down.
MOVES_PER_ROUND = 8


def tuning_groups(config: BenchConfig) -> list[Group]:
    """The tuning episodes: ``tuning_episodes`` tuning seeds per preset and direction."""
    from adapark._config import TRAIN_GENERATOR

    if not 1 <= config.tuning_episodes <= TUNING_SEED_SPAN:
        raise InvalidConfigError(
            f"tuning_episodes must be in [1, {TUNING_SEED_SPAN}], got {config.tuning_episodes}"
        )
    names = presets()
    return [
        Group(
            "tuning",
            dict(TRAIN_GENERATOR),
            "random",
            rev,
            tuple(v for v in names for _ in range(config.tuning_episodes)),
            tuple(v for v in names for _ in range(config.tuning_episodes)),
            tuple(TUNING_SEED0 + s for _ in names for s in range(config.tuning_episodes)),
        )
        for rev in (False, True)
    ]


def _jobs(config: BenchConfig, settings: int) -> list[Job]:
    """The tuning episodes' jobs for ``settings`` heuristic settings, in the bench's world
    (its sensor noise)."""
    return make_jobs(tuning_groups(config), [False] * settings, config.sensor_noise)


def tuning_jobs(config: BenchConfig) -> tuple[list[Job], list[PortablePlanner]]:
    """The η sweep's jobs, and its planners (the adaptive planner with each η of the sweep)."""
    planners = [PortablePlanner("sweep", "adaptive", eta) for eta in ETA_SWEEP]
    return _jobs(config, len(planners)), planners


def tuning_job_count(config: BenchConfig, planners: Sequence[str]) -> int:
    """Jobs of the tuning that ``planners`` need (for a progress bar)."""
    per_setting = len(_jobs(config, 1))
    settings = len(ETA_SWEEP) if "tuned-eta" in planners else 0
    if "tuned-adaptive" in planners:
        settings += len(GRID) + len(REFINE_STEPS) * MOVES_PER_ROUND
    return settings * per_setting


def _parked(
    config: BenchConfig,
    planners: list[PortablePlanner],
    executor: Executor | None,
    tick: Callable[[], None] | None,
) -> list[dict[str, list[bool]]]:
    """Whether each tuning episode parked, per preset (episodes in one fixed order), for each
    of ``planners``."""
    if executor is None:
        from adapark.distributed.executor import LocalExecutor

        executor = LocalExecutor()
    jobs = _jobs(config, len(planners))
    results = executor.map(run_job, jobs, planners, tick)
    out: list[dict[str, list[bool]]] = [{v: [] for v in presets()} for _ in planners]
    for job, (outcomes, _) in zip(jobs, results, strict=True):
        for lane, o in zip(job.lanes, outcomes, strict=True):
            out[job.planner][job.group.vehicles[lane]].append(o == "parked")
    return out


def _counts(parked: list[dict[str, list[bool]]]) -> list[dict[str, list[int]]]:
    """``[parked, episodes]`` per preset, for each planner of :func:`_parked`'s answer."""
    return [{v: [sum(x), len(x)] for v, x in per.items()} for per in parked]


def tune_eta(
    config: BenchConfig,
    tick: Callable[[], None] | None = None,
    *,
    executor: Executor | None = None,
) -> dict[str, Any]:
    """Success rate of each η of :data:`ETA_SWEEP` on tuning seeds; the best η. The jobs of
    :func:`tuning_jobs` run on ``executor`` (default: this process); ``tick`` is called once
    per finished job."""
    names = presets()
    _, planners = tuning_jobs(config)
    groups = tuning_groups(config)
    per_eta = dict(zip(ETA_SWEEP, _counts(_parked(config, planners, executor, tick)), strict=True))

    def best(rate: Callable[[float], float]) -> float:
        # Ties go to the η nearest the paper's.
        return max(ETA_SWEEP, key=lambda e: (rate(e), -abs(e - DEFAULT_ETA)))

    def overall(e: float) -> float:
        return sum(c[0] for c in per_eta[e].values()) / sum(c[1] for c in per_eta[e].values())

    return {
        "eta_m2": best(overall),
        "eta_by_vehicle": {
            v: best(lambda e, v=v: per_eta[e][v][0] / per_eta[e][v][1]) for v in names
        },
        "success_by_eta": {str(e): overall(e) for e in ETA_SWEEP},
        "success_by_vehicle_and_eta": {
            v: {str(e): per_eta[e][v][0] / per_eta[e][v][1] for e in ETA_SWEEP} for v in names
        },
        "episodes": sum(len(g.seeds) for g in groups),
    }


def _moves(s: tuple[float, ...], dk: float, de: float) -> list[tuple[float, ...]]:
    """The :data:`MOVES_PER_ROUND` neighbours of ``s``: each Ki × (1 ± dk), then η ± de (shared
    by the groups), clipped to the action bounds."""
    lo, hi = INITIAL_K_RANGE
    out = []
    for i in range(3):
        for sign in (1, -1):
            k = list(s[:3])
            k[i] = round(min(hi, max(lo, k[i] * (1 + sign * dk))), 4)
            out.append((*k, *s[3:]))
    for sign in (1, -1):
        e = round(min(DEFAULT_ETA_MAX, max(0.0, s[3] + sign * de)), 6)
        out.append((*s[:3], e, e, e))
    return out


def _table_planner(table: dict[str, tuple[float, ...]]) -> PortablePlanner:
    return PortablePlanner(
        "tuning", "adaptive", setting_by_vehicle={v: list(x) for v, x in table.items()}
    )


def _distance_to_paper(s: Sequence[float]) -> float:
    """How far a setting is from the paper's planner (K = 1, η = DEFAULT_ETA): mean |ln Ki| plus
    |η − DEFAULT_ETA| in units of the η range."""
    k = sum(abs(math.log(x)) for x in s[:3]) / 3
    return k + sum(abs(e - DEFAULT_ETA) for e in s[3:]) / 3 / DEFAULT_ETA_MAX


def _clearly_better(a: Sequence[bool], b: Sequence[bool]) -> bool:
    """Whether ``a`` parks more of the same episodes than ``b`` by more than one standard error
    of the paired difference: of the episodes only one of them parks, ``a``'s exceed ``b``'s by
    more than the square root of their number (a sign test at one sigma)."""
    only_a = sum(x and not y for x, y in zip(a, b, strict=True))
    only_b = sum(y and not x for x, y in zip(a, b, strict=True))
    return only_a - only_b > math.sqrt(only_a + only_b)


def _pick(candidates: Sequence[tuple[float, ...]], parked: Sequence[Sequence[bool]]) -> int:
    """The one-standard-error rule: of the candidates that the best (most parked, then first)
    is not :func:`_clearly_better` than, the one nearest the paper's setting (then the more
    parked, then the first). A tuning set of some hundred episodes per preset ranks many
    settings by noise; this keeps the choice from drifting to an extreme setting on a lucky
    draw."""
    counts = [sum(x) for x in parked]
    top = max(range(len(counts)), key=lambda i: (counts[i], -i))
    eligible = [i for i in range(len(counts)) if not _clearly_better(parked[top], parked[i])]
    return min(eligible, key=lambda i: (_distance_to_paper(candidates[i]), -counts[i], i))


def tune_initial_k(
    config: BenchConfig,
    tick: Callable[[], None] | None = None,
    *,
    executor: Executor | None = None,
) -> dict[str, Any]:
    """``tuned-adaptive``: initial K1..K3 and η per preset, by the grid :data:`GRID` and the
    coordinate search :data:`REFINE_STEPS` on the tuning episodes (see the module's docstring
    for the budget). Each preset takes the grid's setting by :func:`_pick` (the one-standard-
    error rule); a move of the search then replaces it only if :func:`_clearly_better` on the
    same tuning episodes. Deterministic: no random draw, ties to the first."""
    names = presets()
    parked = _parked(
        config, [_table_planner(dict.fromkeys(names, g)) for g in GRID], executor, tick
    )
    grid = _counts(parked)
    current: dict[str, tuple[float, ...]] = {}
    best: dict[str, list[bool]] = {}
    for v in names:
        i = _pick(GRID, [parked[j][v] for j in range(len(GRID))])
        current[v], best[v] = GRID[i], parked[i][v]
    rounds = []
    for dk, de in REFINE_STEPS:
        moves = {v: _moves(current[v], dk, de) for v in names}
        tried = _parked(
            config,
            [_table_planner({v: moves[v][m] for v in names}) for m in range(MOVES_PER_ROUND)],
            executor,
            tick,
        )
        moved = []
        for v in names:
            better = [m for m in range(MOVES_PER_ROUND) if _clearly_better(tried[m][v], best[v])]
            if better:
                m = max(better, key=lambda m: (sum(tried[m][v]), -m))
                current[v], best[v] = moves[v][m], tried[m][v]
                moved.append(v)
        rounds.append({"k_step": dk, "eta_step_m2": de, "moved": moved})
    episodes = sum(len(g.seeds) for g in tuning_groups(config))
    return {
        "optimiser": "grid of 18 (shared K × η) and a coordinate search, one-standard-error rule",
        "budget_settings_per_preset": len(GRID) + len(REFINE_STEPS) * MOVES_PER_ROUND,
        "episodes_per_setting": episodes,
        "setting_by_vehicle": {v: list(current[v]) for v in names},
        "tuning_success_by_vehicle": {v: sum(best[v]) / len(best[v]) for v in names},
        "grid_success": {
            _label(g): sum(grid[i][v][0] for v in names) / sum(grid[i][v][1] for v in names)
            for i, g in enumerate(GRID)
        },
        "grid_success_by_vehicle": {
            v: {_label(g): grid[i][v][0] / grid[i][v][1] for i, g in enumerate(GRID)} for v in names
        },
        "rounds": rounds,
        "episodes": episodes * (len(GRID) + len(REFINE_STEPS) * MOVES_PER_ROUND),
    }


def _label(s: Sequence[float]) -> str:
    """``K=0.85 η=0.002`` for a shared setting, all six values otherwise."""
    if len(set(s[:3])) == 1 and len(set(s[3:])) == 1:
        return f"K={s[0]:g} η={s[3]:g}"
    return "K=" + ",".join(f"{k:g}" for k in s[:3]) + " η=" + ",".join(f"{e:g}" for e in s[3:])
