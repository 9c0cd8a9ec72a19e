"""``adapark.bench``: the package's names."""

import importlib

from adapark import bench


def test_every_name_of_the_package_resolves_to_its_module():
    """Everything ``adapark.bench`` exported as one module still imports from it, and each name
    is the object of the module that holds it."""
    for name in bench.__all__:
        value = getattr(bench, name)
        module = getattr(value, "__module__", None)
        if module and module.startswith("adapark.bench."):
            assert getattr(importlib.import_module(module), name) is value
    for name in ("BenchConfig", "Planner", "Group", "run", "run_group", "tune_eta", "wilson"):
        assert name in bench.__all__
