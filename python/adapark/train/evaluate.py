"""Trained models on the bench's suites: success rates from :func:`adapark.bench.run`.

The seeds of a recipe (:mod:`adapark.train.seeds`) and the speed measurement
(:mod:`adapark.train.speed`) judge models as ``adapark bench`` does, by running it: the same
suites, the same episodes, the same statistics. Nothing here steps an episode itself.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

from adapark._adapark import InvalidConfigError

#: The suite file that chooses among trained models (never used to report them).
VALIDATION_SUITE = "docs/suites/validation.json"
#: The suite file of unseen scenes, reported beside the built-in held-out suite.
UNSEEN_SUITE = "docs/suites/unseen.json"


def suite_path(path: str | Path, flag: str) -> str:
    """``path`` as given if it exists, else relative to the repository of this checkout (the
    suite files live in ``docs/suites/``, not in the package); an error naming ``flag``."""
    p = Path(path)
    if p.is_file():
        return str(p)
    in_repo = Path(__file__).resolve().parents[3] / p
    if not p.is_absolute() and in_repo.is_file():
        return str(in_repo)
    raise InvalidConfigError(f"{flag}: no suite file {str(path)!r}")


def success_rates(
    models: Mapping[str, str | Path],
    *,
    suites: Sequence[str] = (),
    suite_files: Sequence[str | Path] = (),
    out_dir: str | Path,
    log: Callable[[str], None] | None = None,
) -> dict[str, dict[str, dict[str, Any]]]:
    """Parked rate of each model (name -> ``NAME.zip``) on every suite, all vehicles:
    ``{model: {suite: {"parked": p, "ci95": [lo, hi], "n": n}}}``, by one ``adapark bench``
    run (report in ``out_dir``)."""
    from adapark.bench import BenchConfig, run

    config = BenchConfig(
        planners=(),
        suites=tuple(suites),
        suite_files=tuple(str(f) for f in suite_files),
        out_dir=str(out_dir),
        plots=False,
        progress=False,
        extra={name: str(path) for name, path in models.items()},
    )
    report = run(config, log)
    out: dict[str, dict[str, dict[str, Any]]] = {name: {} for name in models}
    for row in report["rows"]:
        if row["vehicle"] == "all" and row["planner"] in out:
            out[row["planner"]][row["suite"]] = {
                "parked": row["parked"],
                "ci95": row["parked_ci95"],
                "n": row["n"],
            }
    return out
