"""Ray itself: importing it, starting a local instance or joining a cluster, and checking that
the cluster's workers can run adapark, each failure as one :class:`InvalidConfigError` naming
the fix."""

from __future__ import annotations

import socket
from types import ModuleType
from typing import Any

from adapark._adapark import InvalidConfigError

#: Seconds to wait for a TCP connection to a cluster's address before calling it unreachable.
CONNECT_TIMEOUT_S = 5.0

#: Seconds to wait for the probe task of each node (it imports adapark there).
PROBE_TIMEOUT_S = 120.0


def require_ray() -> ModuleType:
    """The ``ray`` module, or an error saying how to install it."""
    try:
        import ray
    except ImportError:
        raise InvalidConfigError(
            "this needs Ray, an optional extra of adapark: pip install 'adapark[ray]' "
            "(from a checkout: pip install '.[ray]')"
        ) from None
    return ray


def _host_port(address: str) -> tuple[str, int] | None:
    """(host, port) of ``HOST:PORT`` or ``ray://HOST:PORT``; None for other forms."""
    rest = address.removeprefix("ray://")
    host, sep, port = rest.rpartition(":")
    if not sep or not port.isdigit():
        return None
    return host.strip("[]") or "127.0.0.1", int(port)


def _check_reachable(address: str) -> None:
    hp = _host_port(address)
    if hp is None:
        raise InvalidConfigError(
            f"Ray address {address!r} is not HOST:PORT, ray://HOST:PORT or 'auto'"
        )
    try:
        with socket.create_connection(hp, timeout=CONNECT_TIMEOUT_S):
            pass
    except OSError as e:
        raise InvalidConfigError(
            f"cannot reach a Ray cluster at {address} ({e.strerror or e}): start its head with "
            "`ray start --head --port=PORT` on that host, or check the address"
        ) from None


def connect(address: str | None = None, num_cpus: int | None = None) -> Any:
    """Starts or joins Ray and checks every node can run adapark; returns the ``ray`` module.

    ``address`` None starts a new local instance (``num_cpus`` CPUs, default all of this
    machine), whatever ``RAY_ADDRESS`` or the address file of an earlier ``ray start`` (which
    outlives a cluster that was killed) say; ``"auto"`` joins the cluster started on this
    machine by ``ray start``; ``HOST:PORT`` (or ``ray://HOST:PORT`` for Ray Client) joins that
    cluster. When Ray is already initialised in
    this process it is used as it is.
    """
    ray = require_ray()
    if not ray.is_initialized():
        kwargs: dict[str, Any] = {"include_dashboard": False, "log_to_driver": False}
        if address is None:
            # "local": never the cluster that RAY_ADDRESS or a stale address file names.
            kwargs["address"] = "local"
            kwargs["num_cpus"] = num_cpus
        else:
            if address != "auto":
                _check_reachable(address)
            kwargs["address"] = address
        try:
            ray.init(**kwargs)
        except ConnectionError as e:
            raise InvalidConfigError(
                f"no Ray cluster found at {address!r} ({e}): start one with `ray start --head`, "
                "or give --ray no address to start a local instance"
            ) from None
    check_workers(ray)
    return ray


def check_workers(ray: Any) -> None:
    """Runs a probe task on every alive node: each must import the same adapark as this
    process. The probe is a closure, so that it reaches a node without adapark by value."""
    import adapark

    expected = adapark.__version__

    def probe() -> tuple[str, str]:
        try:
            import adapark as pkg

            return ("ok", str(pkg.__version__))
        except Exception as e:  # any import failure is the answer
            return ("missing", f"{type(e).__name__}: {e}")

    from ray.util.scheduling_strategies import NodeAffinitySchedulingStrategy

    remote = ray.remote(num_cpus=0, max_retries=0)(probe)
    nodes = [n for n in ray.nodes() if n.get("Alive")]
    refs = {
        n.get("NodeManagerAddress", "?"): remote.options(
            scheduling_strategy=NodeAffinitySchedulingStrategy(n["NodeID"], soft=False)
        ).remote()
        for n in nodes
    }
    try:
        answers = dict(
            zip(refs, ray.get(list(refs.values()), timeout=PROBE_TIMEOUT_S), strict=True)
        )
    except ray.exceptions.GetTimeoutError:
        raise InvalidConfigError(
            f"the Ray cluster did not run a probe task within {PROBE_TIMEOUT_S:.0f} s: "
            "check that its nodes have free CPUs (`ray status`)"
        ) from None
    for node, (status, detail) in answers.items():
        if status != "ok":
            raise InvalidConfigError(
                f"a Ray worker on node {node} cannot import adapark ({detail}): install the "
                f"same adapark ({expected}) on every node, e.g. pip install 'adapark[ray]'"
            )
        if detail != expected:
            raise InvalidConfigError(
                f"a Ray worker on node {node} has adapark {detail}, this process {expected}: "
                "install the same version on every node"
            )
