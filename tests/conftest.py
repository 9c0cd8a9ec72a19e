"""Shared fixtures of the Python tests."""

import os

os.environ.setdefault("MPLBACKEND", "Agg")
