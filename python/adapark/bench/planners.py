"""The rows of ``adapark bench``: heuristic planners and learned policies, resolved from names.

Any planner can also be a path to an SB3 zip saved by ``adapark train``, or ``NAME=PATH.zip``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from adapark import _adapark
from adapark._adapark import DEFAULT_ETA, InvalidConfigError
from adapark.bench.suites import preset_lengths

#: Default planners, in table order.
DEFAULT_PLANNERS = (
    "static",
    "dimension-aware",
    "paper-adaptive",
    "tuned-eta",
    "tuned-adaptive",
    "learned-eta",
    "learned-initial-k",
    "learned-delta-k",
    "rl-steer",
    "oracle",
)
#: Heuristics tuned on tuning seeds before the run (:mod:`adapark.bench.tuning`).
TUNED = ("tuned-eta", "tuned-adaptive")
#: The row that picks the best of a set of settings per episode in hindsight
#: (:mod:`adapark.bench.oracle`): an upper bound, not a planner.
ORACLE = "oracle"
HEURISTICS: dict[str, tuple[str, float]] = {
    "static": ("static", 0.0),
    "dimension-aware": ("dimension-aware", 0.0),
    "paper-adaptive": ("adaptive", DEFAULT_ETA),
}


@dataclass
class Planner:
    """A row of the benchmark: a heuristic (variant, η) or a learned policy."""

    name: str
    variant: str = "adaptive"
    eta: float = 0.0
    policy: Any = None
    model_path: str | None = None
    #: η per preset (m²), overriding ``eta``; other sizes take the η of the preset nearest in
    #: length.
    eta_by_vehicle: dict[str, float] | None = None
    #: Initial K1..K3 of the adaptive planner (the other variants fix Ki = 1).
    initial_k: tuple[float, float, float] = (1.0, 1.0, 1.0)
    #: ``[K1, K2, K3, η1, η2, η3]`` per preset, overriding ``initial_k``, ``eta`` and
    #: ``eta_by_vehicle``; other sizes take the setting of the preset nearest in length.
    setting_by_vehicle: dict[str, list[float]] | None = None

    @property
    def learned(self) -> bool:
        return self.policy is not None

    @property
    def trained_on_reactive(self) -> bool:
        """A learned planner trained with the reactive parking controller, removed in v0.2.0
        (:attr:`adapark.policy.LearnedPolicy.trained_on_reactive`): it runs on the planned
        manoeuvre here."""
        return self.learned and bool(getattr(self.policy, "trained_on_reactive", False))

    def eta_for(self, vehicle: Any) -> float:
        """The η this heuristic uses for ``vehicle`` (a preset name or (L, W))."""
        table = self.eta_by_vehicle
        return _nearest(table, vehicle) if table else self.eta

    def setting_for(self, vehicle: Any) -> tuple[float, ...]:
        """``(K1, K2, K3, η1, η2, η3)`` of this heuristic for ``vehicle``."""
        if self.setting_by_vehicle:
            return tuple(float(x) for x in _nearest(self.setting_by_vehicle, vehicle))
        eta = self.eta_for(vehicle)
        return (*self.initial_k, eta, eta, eta)

    def describe(self) -> dict[str, Any]:
        if self.learned:
            prov = self.policy.provenance
            row: dict[str, Any] = {
                "name": self.name,
                "kind": self.policy.kind,
                "model": self.model_path,
                "trained": {
                    k: prov.get(k)
                    for k in ("command", "seed", "commit", "timesteps", "wall_time_s")
                },
            }
            frame_stack = getattr(self.policy, "frame_stack", 1)
            if frame_stack > 1:
                row["frame_stack"] = frame_stack
            if self.trained_on_reactive:
                row["trained_parking"] = "reactive"
            return row
        if self.setting_by_vehicle:
            return {
                "name": self.name,
                "variant": self.variant,
                "initial_k_and_eta_m2": self.setting_by_vehicle,
            }
        out: dict[str, Any] = {
            "name": self.name,
            "variant": self.variant,
            "eta_m2": self.eta_by_vehicle or self.eta,
        }
        if self.initial_k != (1.0, 1.0, 1.0):
            out["initial_k"] = list(self.initial_k)
        return out


def _nearest(table: dict[str, Any], vehicle: Any) -> Any:
    """``table``'s entry for ``vehicle``: its own if a preset in it, else the entry of the preset
    nearest in body length."""
    if isinstance(vehicle, str) and vehicle in table:
        return table[vehicle]
    length = (
        vehicle[0] if isinstance(vehicle, tuple) else _adapark.vehicle_spec(vehicle)["length_m"]
    )
    lengths = {n: x for n, x in preset_lengths().items() if n in table}
    nearest = min(lengths, key=lambda n: abs(lengths[n] - length))
    return table[nearest]


def resolve_planners(
    names: Sequence[str],
    tuning: Mapping[str, Any] | None,
    extra: Mapping[str, str] | None = None,
) -> tuple[list[Planner], list[str]]:
    """The planners named (``names``, then the models of ``extra``, NAME → PATH.zip) and notes
    on those skipped (a shipped model that is missing). ``tuning`` holds the tuned heuristics'
    settings (:mod:`adapark.bench.tuning`), needed when they are named."""
    from adapark import policy as policy_mod

    planners, notes = [], []
    entries: list[tuple[str, str | None]] = [(p, None) for p in names]
    entries += list((extra or {}).items())
    for name, path in entries:
        if path is None and (name.endswith(".zip") or "/" in name):
            name, path = Path(name).stem, name
        if path is not None and name == ORACLE:
            raise InvalidConfigError(
                f"{ORACLE!r} names the oracle's row; give the model another name"
            )
        if path is None and name in HEURISTICS:
            variant, eta = HEURISTICS[name]
            planners.append(Planner(name, variant, eta))
        elif path is None and name == "tuned-eta":
            t = (tuning or {}).get(name)
            if t is None:
                raise InvalidConfigError("tuned-eta needs the η sweep")
            planners.append(
                Planner(name, "adaptive", t["eta_m2"], eta_by_vehicle=t["eta_by_vehicle"])
            )
        elif path is None and name == "tuned-adaptive":
            t = (tuning or {}).get(name)
            if t is None:
                raise InvalidConfigError("tuned-adaptive needs the K and η tuning")
            planners.append(Planner(name, "adaptive", setting_by_vehicle=t["setting_by_vehicle"]))
        elif path is None and name == ORACLE:
            raise InvalidConfigError("the oracle is not a planner: the bench's runner builds it")
        else:
            if path is None:
                if name not in policy_mod.SHIPPED_MODELS:
                    raise InvalidConfigError(
                        f"unknown planner {name!r}: use {DEFAULT_PLANNERS}, a path to an SB3 "
                        "zip, or NAME=PATH.zip"
                    )
                shipped = policy_mod.shipped_model(name)
                if shipped is None:
                    notes.append(f"{name}: no model ships with this package; skipped")
                    continue
                path = str(shipped)
            try:
                pol = policy_mod.load_policy(path)
            except InvalidConfigError as e:
                if name in policy_mod.SHIPPED_MODELS and "stable-baselines3" in str(e):
                    notes.append(f"{name}: {e}; skipped")
                    continue
                raise
            planners.append(Planner(name, policy=pol, model_path=str(path)))
    return planners, notes
