"""The bench's unit of work: some lanes of one group under one planner.

Both the local run and ``adapark bench --ray`` split the groups into the same jobs
(:func:`make_jobs`) and run :func:`run_job` on each, so the episodes, and the report gathered
from them, are the same whichever executor ran them. A planner travels with its job as a
:class:`PortablePlanner`: a heuristic as its fields, a learned policy as the bytes of its files
(``NAME.zip``, ``NAME.json``, ``NAME.vecnormalize.pkl``), so workers need no shared file
system.
"""

from __future__ import annotations

import hashlib
import tempfile
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from adapark.bench import episodes
from adapark.bench.episodes import _subgroup, run_group
from adapark.bench.planners import Planner
from adapark.bench.suites import Group

#: Most lanes of one job: large groups (the randomised suites' hundreds of lanes) split into
#: chunks of about this many, so that a cluster can spread them.
LANES_PER_JOB = 128

#: Sidecar files of a learned model, by suffix, next to ``NAME.zip``.
MODEL_SUFFIXES = (".zip", ".json", ".vecnormalize.pkl")


@dataclass(frozen=True)
class Job:
    """Lanes ``lanes`` of ``group`` under planner number ``planner`` of the job's context."""

    group: Group
    lanes: tuple[int, ...]
    planner: int
    sensor_noise: float


@dataclass
class PortablePlanner:
    """A :class:`Planner` without live objects: what a worker needs to rebuild it."""

    name: str
    variant: str = "adaptive"
    eta: float = 0.0
    eta_by_vehicle: dict[str, float] | None = None
    initial_k: tuple[float, float, float] = (1.0, 1.0, 1.0)
    setting_by_vehicle: dict[str, list[float]] | None = None
    model_path: str | None = None
    #: The learned model's files by suffix (:data:`MODEL_SUFFIXES`); None for a heuristic.
    model_files: dict[str, bytes] | None = None
    digest: str = field(default="", compare=False)

    @classmethod
    def of(cls, planner: Planner) -> PortablePlanner:
        files = None
        digest = ""
        if planner.learned:
            stem = str(planner.model_path).removesuffix(".zip")
            files = {}
            for suffix in MODEL_SUFFIXES:
                p = Path(stem + suffix)
                if p.is_file():
                    files[suffix] = p.read_bytes()
            h = hashlib.sha256()
            for suffix in sorted(files):
                h.update(suffix.encode() + b"\0" + files[suffix])
            digest = h.hexdigest()
        return cls(
            planner.name,
            planner.variant,
            planner.eta,
            planner.eta_by_vehicle,
            planner.initial_k,
            planner.setting_by_vehicle,
            planner.model_path,
            files,
            digest,
        )

    def planner(self) -> Planner:
        """The planner, its policy loaded (once per process and model)."""
        base = Planner(
            self.name,
            self.variant,
            self.eta,
            model_path=self.model_path,
            eta_by_vehicle=self.eta_by_vehicle,
            initial_k=self.initial_k,
            setting_by_vehicle=self.setting_by_vehicle,
        )
        if self.model_files is None:
            return base
        return replace(base, policy=_load_cached(self.digest, self.model_files))


_POLICIES: dict[str, Any] = {}


def _one_torch_thread() -> None:
    # Small MLPs on few cores: one torch thread is much faster (see adapark.train).
    try:
        import torch
    except ImportError:
        return
    if torch.get_num_threads() != 1:
        torch.set_num_threads(1)


def _load_cached(digest: str, files: dict[str, bytes]) -> Any:
    if digest not in _POLICIES:
        from adapark import policy as policy_mod

        with tempfile.TemporaryDirectory(prefix="adapark-model-") as tmp:
            stem = Path(tmp) / "model"
            for suffix, data in files.items():
                Path(str(stem) + suffix).write_bytes(data)
            _POLICIES[digest] = policy_mod.load_policy(str(stem) + ".zip")
    return _POLICIES[digest]


def chunks(n: int, size: int) -> list[tuple[int, ...]]:
    """``range(n)`` in consecutive chunks of ``size`` lanes (the last may be shorter)."""
    if size < 1:
        raise ValueError(f"chunk size must be >= 1, got {size}")
    return [tuple(range(i, min(i + size, n))) for i in range(0, n, size)]


def make_jobs(
    groups: list[Group],
    learned: Sequence[bool],
    sensor_noise: float,
    size: int | None = None,
) -> list[Job]:
    """Every planner (by index into ``learned``) on every group, planner-major, each group in
    chunks of at most ``size`` lanes (default :data:`LANES_PER_JOB`).

    A heuristic planner's lanes run in Rust, each on its own generator, so a lane's episode
    does not depend on its batch. A learned planner's chunks are whole blocks of
    :data:`adapark.bench.episodes.PREDICT_BLOCK` lanes (``size`` rounded down to a multiple,
    at least one block), so that every lane is predicted in the same block as in the whole
    group.
    """
    size = LANES_PER_JOB if size is None else size
    block = episodes.PREDICT_BLOCK
    out = []
    for p, is_learned in enumerate(learned):
        step = max(1, size // block) * block if is_learned else size
        for g in groups:
            for lanes in chunks(len(g.seeds), step):
                out.append(Job(g, lanes, p, sensor_noise))
    return out


def run_job(job: Job, planners: list[PortablePlanner]) -> tuple[list[str], list[dict[str, Any]]]:
    """Outcomes and metrics of the job's lanes, in lane order."""
    _one_torch_thread()
    planner = planners[job.planner].planner()
    outcomes, metrics, _ = run_group(_subgroup(job.group, job.lanes), planner, job.sensor_noise)
    return outcomes, metrics
