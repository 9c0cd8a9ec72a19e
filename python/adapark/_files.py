"""Reading the JSON and TOML files users hand the CLI (training configs, sweeps)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from adapark._adapark import InvalidConfigError


def _toml_loads(text: str) -> dict[str, Any]:
    try:
        import tomllib
    except ModuleNotFoundError:  # Python 3.10
        try:
            import tomli as tomllib  # type: ignore[no-redef]
        except ModuleNotFoundError as e:
            raise InvalidConfigError("TOML files need Python >= 3.11 or tomli") from e
    return tomllib.loads(text)


def read_table(path: str | Path, what: str) -> dict[str, Any]:
    """The table of a JSON file, or of a TOML one (``.toml``); errors name ``what`` and the
    file: unreadable, malformed, or not a table."""
    p = Path(path)
    where = f"{what} {str(p)!r}"
    try:
        text = p.read_text()
    except OSError as e:
        raise InvalidConfigError(f"{where}: {e.strerror}") from None
    try:
        data = _toml_loads(text) if p.suffix == ".toml" else json.loads(text)
    except ValueError as e:
        raise InvalidConfigError(f"{where}: {e}") from None
    if not isinstance(data, dict):
        raise InvalidConfigError(f"{where}: must be a table/object")
    return data
