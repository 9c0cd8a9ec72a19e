"""Figures of one episode like the paper's Figs. 5-7: the path with the car's footprint at
intervals over walls, obstacles and the slot, and the traces of K1..K3."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np


def footprints(
    trace: dict[str, np.ndarray], length_m: float, width_m: float, every: int
) -> np.ndarray:
    """Corners (k × 4 × 2, metres) of the body at every ``every``-th tick and the last one."""
    n = len(trace["x_m"])
    idx = np.unique(np.append(np.arange(0, n, max(1, every)), n - 1)) if n else np.array([], int)
    x, y, h = trace["x_m"][idx], trace["y_m"][idx], trace["heading_rad"][idx]
    local = 0.5 * np.array([[length_m, width_m], [-length_m, width_m], [-length_m, -width_m],
                            [length_m, -width_m]])  # fmt: skip
    c, s = np.cos(h)[:, None], np.sin(h)[:, None]
    xs = x[:, None] + c * local[None, :, 0] - s * local[None, :, 1]
    ys = y[:, None] + s * local[None, :, 0] + c * local[None, :, 1]
    return np.stack([xs, ys], axis=-1)


def plot_episode(
    result: dict[str, Any], path: str | Path, every: int = 25, title: str = ""
) -> None:
    """Writes a PNG of a :func:`adapark.simulate` result to ``path``."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle, Polygon, Rectangle

    trace, vehicle, scenario = result["trace"], result["vehicle"], result["scenario"]
    fig, (ax, kx) = plt.subplots(
        1, 2, figsize=(13, 5.5), gridspec_kw={"width_ratios": [1.6, 1]}, constrained_layout=True
    )
    slot = scenario["slot"]
    ax.add_patch(
        Rectangle(
            (slot["x_min_m"], slot["kerb_y_m"]),
            slot["x_max_m"] - slot["x_min_m"],
            slot["depth_m"],
            facecolor="#f6e28c",
            edgecolor="#c8a028",
            label="slot",
        )
    )
    for body in result["bodies"]:
        colour = "#c8463c" if body["obstacle"] else "#46464c"
        alpha = 1.0 if body["active"] else 0.3
        if body["kind"] == "polygon":
            ax.add_patch(Polygon(body["points"], closed=True, color=colour, alpha=alpha))
        else:
            ax.add_patch(Circle(body["center"], body["radius"], color=colour, alpha=alpha))
    for corners in footprints(trace, vehicle["length_m"], vehicle["width_m"], every):
        ax.add_patch(Polygon(corners, closed=True, fill=False, edgecolor="#1e50aa", lw=0.8))
    avoiding = trace["avoiding"]
    ax.plot(trace["x_m"], trace["y_m"], color="#286ec8", lw=1.5, label="path (body centre)")
    if avoiding.any():
        ax.scatter(
            trace["x_m"][avoiding], trace["y_m"][avoiding], s=4, color="#962896", label="avoiding"
        )
    gx, gy, _ = result["goal"]
    ax.plot([gx], [gy], marker="x", color="#1ea03c", ms=10, label="goal")
    world = scenario["world"]
    ax.set_xlim(0, world["width_m"])
    ax.set_ylim(0, world["height_m"])
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    m = result["metrics"]
    ax.set_title(
        title
        or f"{scenario['name']} · {vehicle['name']} · {result['outcome']} "
        f"({m['steps']} ticks, clearance {m['min_clearance_m']:.2f} m)"
    )
    ax.legend(loc="upper left", fontsize=8)
    k = trace["k"]
    for i, name in enumerate(("K1 (left)", "K2 (front)", "K3 (right)")):
        kx.plot(trace["time_s"], k[:, i] if len(k) else [], label=name)
    lo, hi = result["k_bounds"]
    kx.axhline(lo, color="grey", ls=":", lw=0.8)
    kx.axhline(hi, color="grey", ls=":", lw=0.8, label="eq. (8) bounds")
    kx.set_xlabel("time (s)")
    kx.set_ylabel("K")
    kx.set_title("adaptive dimension factors")
    kx.legend(fontsize=8)
    fig.savefig(path, dpi=110)
    plt.close(fig)
