"""One thread at a time in an environment: the exclusion guard of every env of the package.

The single envs, the native vector envs and the stable-baselines3 VecEnv are not thread-safe
(they own mutable native buffers). Instead of blocking, a call made while another thread is
inside one raises ``CallOrderError`` and changes nothing, so that a shared env is a clear error
rather than a silent interleaving.
"""

from __future__ import annotations

import threading
from types import TracebackType
from typing import Any

from adapark._adapark import CallOrderError


def busy_error(what: str) -> CallOrderError:
    """The error of a call on an env that another thread is inside a call on."""
    return CallOrderError(
        f"this {what} is in use by another thread (a step or reset is running); "
        "an environment is not thread-safe: give each thread its own, or guard it with a lock"
    )


class ExclusiveGuard:
    """``with guard:`` holds the guard for a call; entering it while another thread holds it
    raises ``CallOrderError`` (``busy_error(what)``) at once.

    Reentrant: the thread that holds it may enter it again, so that a method holding it can
    call others that take it (and the SB3 VecEnv can hold its vector env's guard around several
    calls). Pickles as a free guard.
    """

    __slots__ = ("_lock", "what")

    def __init__(self, what: str) -> None:
        #: What the error calls the guarded object ("environment", "vector environment").
        self.what = what
        self._lock = threading.RLock()

    def __enter__(self) -> None:
        if not self._lock.acquire(blocking=False):
            raise busy_error(self.what)

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self._lock.release()

    def __getstate__(self) -> dict[str, Any]:
        return {"what": self.what}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.what = state["what"]
        self._lock = threading.RLock()
