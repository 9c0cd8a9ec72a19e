"""``docs/environments.md`` against the code: every keyword, field, preset and default the code
has is on the page with the code's value, and the page lists nothing the code does not have."""

from __future__ import annotations

import inspect
import json
import math
import re
from pathlib import Path
from typing import Any

import pytest
from adapark import InitialKEnv, ParkingEnv, _adapark
from adapark.envs import _base
from adapark.envs.vector import InitialKVectorEnv, NativeVectorEnv, ParkingVectorEnv

PAGE = Path(__file__).resolve().parents[1] / "docs" / "environments.md"


def _table(heading: str) -> list[list[str]]:
    """The rows (cells stripped) of the first table under ``## heading``."""
    text = PAGE.read_text(encoding="utf-8")
    match = re.search(rf"^## {re.escape(heading)}\n(.*?)(?=^## |\Z)", text, re.M | re.S)
    assert match, f"docs/environments.md has no section {heading!r}"
    rows = [
        [c.strip() for c in line.strip().strip("|").split("|")]
        for line in match.group(1).splitlines()
        if line.startswith("|")
    ]
    assert len(rows) > 2, f"section {heading!r} has no table"
    return rows[2:]  # past the header and the rule


def _code(cell: str) -> list[str]:
    return re.findall(r"`([^`]*)`", cell)


def _same(doc: Any, code: Any) -> bool:
    """Equal, numbers to the page's rounding (four significant digits)."""
    if isinstance(code, tuple):
        code = list(code)
    if isinstance(doc, list) and isinstance(code, list):
        return len(doc) == len(code) and all(_same(a, b) for a, b in zip(doc, code, strict=True))
    if isinstance(code, bool) or isinstance(doc, bool) or code is None or doc is None:
        return doc is code
    if isinstance(code, int | float) and isinstance(doc, int | float):
        return math.isclose(doc, code, rel_tol=1e-3, abs_tol=1e-12)
    return doc == code


def _defaults(rows: list[list[str]]) -> dict[str, Any]:
    """``{name: default}`` of a keyword or field table; a default that is not code (prose) is
    ``...``."""
    out: dict[str, Any] = {}
    for row in rows:
        (name,) = _code(row[0])
        default = _code(row[1])
        assert name not in out, f"{name} is listed twice"
        out[name] = json.loads(default[0]) if default else ...
    return out


def _flat(table: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for key, value in table.items():
        if isinstance(value, dict):
            out.update(_flat(value, f"{prefix}{key}."))
        else:
            out[f"{prefix}{key}"] = value
    return out


def _check(doc: dict[str, Any], code: dict[str, Any], what: str) -> None:
    assert set(doc) == set(code), (
        f"{what}: missing from the page {sorted(set(code) - set(doc))}, "
        f"not in the code {sorted(set(doc) - set(code))}"
    )
    for name, value in doc.items():
        if value is not ...:
            assert _same(value, code[name]), f"{what} {name}: page {value!r}, code {code[name]!r}"


def _signature_defaults(fn: Any) -> dict[str, Any]:
    return {
        p.name: p.default
        for p in inspect.signature(fn).parameters.values()
        if p.kind is p.KEYWORD_ONLY or (p.name != "self" and p.kind is p.POSITIONAL_OR_KEYWORD)
    }


def test_env_keywords_and_defaults():
    code = _signature_defaults(_base.native_spec)
    for internal in ("action_low", "action_high", "record_trace"):
        del code[internal]
    parking = _signature_defaults(ParkingEnv.__init__)
    code.update(parking)
    code.update(_signature_defaults(_base.NativeEnv.__init__))
    assert set(_signature_defaults(InitialKEnv.__init__)) <= set(code)
    _check(_defaults(_table("Keywords")), code, "env keyword")


def test_vector_env_keywords_and_defaults():
    code = _signature_defaults(NativeVectorEnv.__init__)
    # Both vector envs take num_envs with the base's default.
    assert _signature_defaults(ParkingVectorEnv.__init__)["num_envs"] == code["num_envs"]
    assert InitialKVectorEnv(num_envs=2).num_envs == 2 and InitialKVectorEnv().num_envs == 1
    code["autoreset_mode"] = code["autoreset_mode"].value
    _check(_defaults(_table("Vector environments")), code, "vector env keyword")


def test_action_modes_and_bounds():
    rows = _table("Actions")
    modes = {_code(r[0])[-1]: r for r in rows}
    agent_modes = {n for n, m in _adapark.ACTION_MODES.items() if m["agent"]}
    assert set(modes) == agent_modes
    for name, row in modes.items():
        mode = _adapark.ACTION_MODES[name]
        assert int(row[1]) == mode["dim"], name
        assert _same(json.loads(_code(row[2])[0]), mode["low"]), name
        assert _same(json.loads(_code(row[3])[0]), mode["high"]), name


def test_observation_names_in_order():
    names = list(_adapark.OBS_NAMES)
    covered: list[str] = []
    for row in _table("Observations"):
        first, _, last = row[0].partition("-")
        lo, hi = int(first), int(last or first)
        listed = _code(row[1])
        expected = names[lo : hi + 1]
        if "…" in row[1]:
            assert listed == [expected[0], expected[-1]], row
        else:
            assert listed == expected, row
        covered += expected
    assert covered == names


def test_reward_presets():
    rows = _table("Reward and infos")
    terms = list(_adapark.REWARD_TERM_NAMES)
    page = {_code(r[0])[0]: dict(zip(terms, map(float, r[1:]), strict=True)) for r in rows}
    assert page == _adapark.REWARD_PRESETS


def test_episode_configuration_fields_and_defaults():
    code = _flat(json.loads(_adapark.default_config_json()))
    # Accepted only to refuse the removed controller with a message (see Versions).
    code.pop("planner.parking", None)
    _check(_defaults(_table("Episode configuration")), code, "config field")


def test_generator_fields_and_defaults():
    code = _flat(json.loads(_adapark.default_generator_json()))
    _check(_defaults(_table("Generator")), code, "generator field")


@pytest.mark.parametrize("preset", _adapark.vehicle_presets(), ids=lambda v: v["name"])
def test_vehicle_presets(preset: dict[str, Any]):
    rows = {_code(r[0])[0]: r for r in _table("Vehicles")}
    assert set(rows) == {v["name"] for v in _adapark.vehicle_presets()}
    row = rows[preset["name"]]
    fields = ("length_m", "width_m", "wheelbase_m", "rear_overhang_m", "max_steer_rad")
    for field, cell in zip(fields, row[1:], strict=True):
        assert _same(float(cell), preset[field]), (preset["name"], field)
    text = PAGE.read_text(encoding="utf-8")
    match = re.search(r"steers at up to ([\d.]+) rad/s and cruises at ([\d.]+) m/s", text)
    assert match, "the Vehicles section states the presets' steering rate and speed"
    assert preset["max_steer_rate_rad_s"] == float(match.group(1))
    assert preset["cruise_speed_m_s"] == float(match.group(2))
