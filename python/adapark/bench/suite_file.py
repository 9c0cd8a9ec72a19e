"""Suites of one's own: ``adapark bench --suite-file FILE`` (JSON, or TOML for ``.toml``).

A suite file describes a scenario distribution and the vehicles and seeds to run on it; every
planner of the bench then runs on it, and it appears in the report as a suite of its own,
like ``random`` and ``held-out``. Fields (all but ``seeds`` optional):

- ``version``: 1.
- ``name``: the suite's name in the report (default: the file's stem): letters, digits,
  ``_.-``, not a built-in suite's.
- ``description``: free text, copied into the report.
- ``generator``: GeneratorConfig fields (``obstacle_count``, ``corridor_width_m``, ...; see
  the core's ``world::generator``), the others at their defaults; checked by the core.
- ``seeds``: the episode seeds, a list of integers or ``{"start": S, "count": N}``; none in
  the tuning range ``[TUNING_SEED0, TUNING_SEED0 + TUNING_SEED_SPAN)``
  (:mod:`adapark.bench.suites`), so that no tuned heuristic has seen an episode.
- ``vehicles``: a list of preset names, ``[L, W]`` pairs in metres, vehicles given by their
  fields (a table of ``name``, ``length_m``, ``width_m``, ``wheelbase_m``, ``rear_overhang_m``,
  ``front_overhang_m``, ``max_steer_rad``, ``max_steer_rate_rad_s``, ``cruise_speed_m_s``;
  ``width_m`` and the length required, the others from the nearest preset as for ``[L, W]``)
  and random ranges ``{"length_m": [lo, hi], "width_m": [lo, hi], "count": n, "seed": s}`` (a
  table with ``count`` or ``seed``, or with a list for ``length_m`` or ``width_m``); default
  every preset.
- ``directions``: ``["forward", "reverse"]`` (the default) or one of them.

A preset, ``[L, W]`` or vehicle given by its fields runs on every seed; the i-th size drawn
from a random range runs once, on ``seeds[i % len(seeds)]``. Rows: presets by name, ``[L, W]``
as ``"LxW m"``, a vehicle given by its fields by its ``name`` (default ``"custom-LxW"``; not a
preset's or another vehicle's), random sizes by size class. An unknown field or a bad value
raises ``InvalidConfigError`` naming the file and the field.
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from adapark import _adapark, _config
from adapark._adapark import AdaparkError, InvalidConfigError
from adapark._files import read_table
from adapark._sizes import random_sizes
from adapark.bench.suites import SUITES, TUNING_SEED0, TUNING_SEED_SPAN, Group, size_class

FIELDS = ("version", "name", "description", "generator", "seeds", "vehicles", "directions")
RANGE_FIELDS = ("length_m", "width_m", "count", "seed")
DIRECTIONS = ("forward", "reverse")


@dataclass(frozen=True)
class SuiteFile:
    """A suite read from a file: its name, the file's table (normalised) and its groups."""

    name: str
    path: str
    spec: dict[str, Any]
    groups: tuple[Group, ...]


def read_suite_file(path: str | Path) -> SuiteFile:
    """The suite of ``path``; ``InvalidConfigError`` naming the file and field if it is bad."""
    where = f"suite file {str(path)!r}"
    data = read_table(path, "suite file")

    def bad(field: str, why: str) -> InvalidConfigError:
        return InvalidConfigError(f"{where}: field `{field}` {why}")

    for key in data:
        if key not in FIELDS:
            raise bad(key, f"is unknown; fields are {', '.join(FIELDS)}")
    if data.get("version", 1) != 1:
        raise bad("version", f"must be 1, got {data['version']!r}")
    name = data.get("name", Path(path).stem)
    if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z0-9][A-Za-z0-9_.-]*", name):
        # It names output files (the success-by-size figure).
        raise bad("name", f"must be letters, digits, '_', '.' or '-', got {name!r}")
    if name in SUITES or name == "tuning":
        raise bad("name", f"{name!r} is a built-in suite's")
    description = data.get("description", "")
    if not isinstance(description, str):
        raise bad("description", "must be a string")
    generator = data.get("generator", {})
    if not isinstance(generator, dict):
        raise bad("generator", "must be a table of GeneratorConfig fields")
    try:
        _adapark.generate_scenario(json.dumps(generator), 0)
    except AdaparkError as e:
        raise InvalidConfigError(f"{where}: field `generator`: {e}") from None
    seeds = _seeds(data.get("seeds"), bad)
    directions = data.get("directions", list(DIRECTIONS))
    if (
        not isinstance(directions, list)
        or not directions
        or any(d not in DIRECTIONS for d in directions)
        or len(set(directions)) != len(directions)
    ):
        raise bad(
            "directions", f"must be a list of {DIRECTIONS} without repeats, got {directions!r}"
        )
    listed = data.get("vehicles", [v["name"] for v in _adapark.vehicle_presets()])
    vehicles, labels, lane_seeds = _vehicles(listed, seeds, bad)
    spec = {
        "name": name,
        "description": description,
        "generator": generator,
        "seeds": seeds,
        "vehicles": listed,
        "directions": directions,
    }
    groups = tuple(
        Group(name, dict(generator), name, d == "reverse", vehicles, labels, lane_seeds)
        for d in DIRECTIONS
        if d in directions
    )
    return SuiteFile(name, str(path), spec, groups)


def _seeds(value: Any, bad: Any) -> list[int]:
    if value is None:
        raise bad("seeds", "is missing: give a list of integers or {start, count}")
    if isinstance(value, dict):
        extra = set(value) - {"start", "count"}
        if extra:
            raise bad(f"seeds.{sorted(extra)[0]}", "is unknown; seeds takes start and count")
        start, count = value.get("start"), value.get("count")
        for key, v in (("start", start), ("count", count)):
            if not _is_int(v) or v < (1 if key == "count" else 0):
                raise bad(f"seeds.{key}", f"must be an integer >= {int(key == 'count')}, got {v!r}")
        if count > 100_000:
            raise bad("seeds.count", f"must be at most 100000, got {count}")
        value = list(range(start, start + count))
    if not isinstance(value, list) or not value:
        raise bad(
            "seeds", f"must be a non-empty list of integers or {{start, count}}, got {value!r}"
        )
    for i, s in enumerate(value):
        if not _is_int(s) or not 0 <= s < 2**63:
            raise bad(f"seeds[{i}]", f"must be an integer in [0, 2^63), got {s!r}")
        if TUNING_SEED0 <= s < TUNING_SEED0 + TUNING_SEED_SPAN:
            raise bad(
                f"seeds[{i}]",
                f"= {s} is a tuning seed ([{TUNING_SEED0}, {TUNING_SEED0 + TUNING_SEED_SPAN}) "
                "tunes the tuned heuristics); choose others",
            )
    if len(set(value)) != len(value):
        raise bad("seeds", "has repeats")
    return list(value)


def _is_int(v: Any) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)


def _is_num(v: Any) -> bool:
    return isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v)


def _vehicles(
    value: Any, seeds: list[int], bad: Any
) -> tuple[tuple[Any, ...], tuple[str, ...], tuple[int, ...]]:
    if not isinstance(value, list) or not value:
        raise bad("vehicles", "must be a non-empty list")
    vehicles: list[Any] = []
    labels: list[str] = []
    lane_seeds: list[int] = []
    seen: set[Any] = set()
    labelled: dict[str, Any] = {}
    for i, entry in enumerate(value):
        field = f"vehicles[{i}]"
        if isinstance(entry, dict) and _is_range(entry):
            sizes = _range(entry, field, bad)
            for j, lw in enumerate(sizes):
                vehicles.append(lw)
                labels.append(size_class(lw[0]))
                lane_seeds.append(seeds[j % len(seeds)])
                # A named vehicle may not take a size class's label.
                if labelled.setdefault(size_class(lw[0]), _SIZE_CLASS) is not _SIZE_CLASS:
                    raise bad(
                        field,
                        f"draws sizes labelled {size_class(lw[0])!r}, the label of another "
                        "vehicle; name that one apart",
                    )
            continue
        if isinstance(entry, str):
            vehicle: Any = entry
        elif isinstance(entry, list) and len(entry) == 2 and all(_is_num(x) for x in entry):
            vehicle = (float(entry[0]), float(entry[1]))
        elif isinstance(entry, dict):
            try:
                vehicle = _adapark.vehicle_fields_json(entry)
            except AdaparkError as e:
                raise bad(field, f"is not a vehicle: {e}") from None
        else:
            raise bad(
                field,
                "must be a preset name, [L, W], a table of vehicle fields or a random range, "
                f"got {entry!r}",
            )
        _check_vehicle(vehicle, field, bad)
        label = _config.vehicle_label(vehicle)
        if isinstance(entry, dict) and label in _presets():
            raise bad(f"{field}.name", f"{label!r} is a preset's; give the vehicle its own")
        if vehicle in seen:
            raise bad(field, f"repeats {entry!r}")
        seen.add(vehicle)
        if labelled.setdefault(label, vehicle) != vehicle:
            raise bad(field, f"has the label {label!r} of another vehicle; name it apart")
        for s in seeds:
            vehicles.append(vehicle)
            labels.append(label)
            lane_seeds.append(s)
    return tuple(vehicles), tuple(labels), tuple(lane_seeds)


#: Stands in ``labelled`` for the random sizes of a size class.
_SIZE_CLASS = object()


def _presets() -> list[str]:
    return [v["name"] for v in _adapark.vehicle_presets()]


def _is_range(entry: dict[str, Any]) -> bool:
    """Whether a table of ``vehicles`` is a random range (else a vehicle's fields)."""
    return (
        "count" in entry
        or "seed" in entry
        or any(isinstance(entry.get(k), list) for k in ("length_m", "width_m"))
    )


def _range(entry: dict[str, Any], field: str, bad: Any) -> list[tuple[float, float]]:
    for key in entry:
        if key not in RANGE_FIELDS:
            raise bad(
                f"{field}.{key}", f"is unknown; a random range takes {', '.join(RANGE_FIELDS)}"
            )
    ranges = []
    for key in ("length_m", "width_m"):
        r = entry.get(key)
        if not (
            isinstance(r, list) and len(r) == 2 and all(_is_num(x) for x in r) and r[0] <= r[1]
        ):
            raise bad(f"{field}.{key}", f"must be [lo, hi] in metres with lo <= hi, got {r!r}")
        ranges.append((float(r[0]), float(r[1])))
    for key, lo, hi in (("count", 1, 100_000), ("seed", 0, 2**63 - 1)):
        v = entry.get(key)
        if not _is_int(v) or not lo <= v <= hi:
            raise bad(f"{field}.{key}", f"must be an integer in [{lo}, {hi}], got {v!r}")
    (l_lo, l_hi), (w_lo, w_hi) = ranges
    for corner in ((l_lo, w_lo), (l_hi, w_hi)):
        _check_vehicle(corner, field, bad)
    return random_sizes(entry["count"], (ranges[0], ranges[1]), entry["seed"])


def _check_vehicle(vehicle: Any, field: str, bad: Any) -> None:
    try:
        _adapark.vehicle_spec(vehicle)
    except AdaparkError as e:
        raise bad(field, f"is not a vehicle: {e}") from None
