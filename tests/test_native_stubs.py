"""``adapark/_adapark.pyi`` matches the native module, checked by mypy's stubtest.

stubtest imports the compiled module and compares every name, signature (defaults included),
class and ``__all__`` with the stub file, so a change on either side that the other does not
follow fails here.
"""

import subprocess
import sys

import pytest


def test_stub_file_matches_the_native_module():
    pytest.importorskip("mypy.stubtest")
    run = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "adapark._adapark"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert run.returncode == 0, run.stdout + run.stderr
    assert "Success: no issues found" in run.stdout
