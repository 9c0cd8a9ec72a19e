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
    local = 0.5 * np.array(
        [[length_m, width_m], [-length_m, width_m], [-length_m, -width_m], [length_m, -width_m]]
    )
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
    from matplotlib.patches import Polygon

    trace, vehicle, scenario = result["trace"], result["vehicle"], result["scenario"]
    fig, (ax, kx) = plt.subplots(
        1, 2, figsize=(13, 5.5), gridspec_kw={"width_ratios": [1.6, 1]}, constrained_layout=True
    )
    draw_world(ax, result)
    for corners in footprints(trace, vehicle["length_m"], vehicle["width_m"], every):
        ax.add_patch(Polygon(corners, closed=True, fill=False, edgecolor="#1e50aa", lw=0.8))
    avoiding = trace["avoiding"]
    ax.plot(trace["x_m"], trace["y_m"], color="#286ec8", lw=1.5, label="path (body centre)")
    if avoiding.any():
        ax.scatter(
            trace["x_m"][avoiding], trace["y_m"][avoiding], s=4, color="#962896", label="avoiding"
        )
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


def draw_world(ax: Any, result: dict[str, Any]) -> None:
    """The slot, walls and obstacles of a :func:`adapark.simulate` result, and the goal."""
    from matplotlib.patches import Circle, Polygon, Rectangle

    scenario = result["scenario"]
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
    gx, gy, _ = result["goal"]
    ax.plot([gx], [gy], marker="x", color="#1ea03c", ms=10, label="goal", ls="none")
    world = scenario["world"]
    ax.set_xlim(0, world["width_m"])
    ax.set_ylim(0, world["height_m"])
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")


#: Colours of the planners in the bench figures, in table order.
PLANNER_COLOURS = (
    "#7f7f7f",
    "#8c564b",
    "#1f77b4",
    "#17becf",
    "#d62728",
    "#ff7f0e",
    "#2ca02c",
    "#9467bd",
    "#e377c2",
    "#bcbd22",
)


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def plot_trajectories(
    world: dict[str, Any], runs: list[dict[str, Any]], path: str | Path, every: int = 40
) -> None:
    """The paths of several planners on one scenario, with the footprint at intervals (like
    the paper's Figs. 5, 7 and 9). ``runs``: dicts of ``planner``, ``outcome``, ``trace``."""
    plt = _plt()
    from matplotlib.patches import Polygon

    vehicle = world["vehicle"]
    fig, ax = plt.subplots(figsize=(8, 7), constrained_layout=True)
    draw_world(ax, world)
    for i, run in enumerate(runs):
        colour = PLANNER_COLOURS[i % len(PLANNER_COLOURS)]
        trace = run["trace"]
        for corners in footprints(trace, vehicle["length_m"], vehicle["width_m"], every):
            ax.add_patch(
                Polygon(corners, closed=True, fill=False, edgecolor=colour, lw=0.5, alpha=0.6)
            )
        ax.plot(
            trace["x_m"],
            trace["y_m"],
            color=colour,
            lw=1.6,
            label=f"{run['planner']}: {run['outcome']}",
        )
    direction = "reverse" if world["config"]["reverse"] else "forward"
    ax.set_title(f"{world['scenario']['name']} · {vehicle['name']} · {direction}")
    ax.legend(loc="upper left", fontsize=8)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_k_traces(world: dict[str, Any], runs: list[dict[str, Any]], path: str | Path) -> None:
    """K1..K3 over time of several planners on one episode (like Figs. 6b, 7b, 9b); a run whose
    ``adapts`` is false (a policy steering the car itself) is left out."""
    plt = _plt()
    fig, axes = plt.subplots(1, 3, figsize=(14, 4), sharey=True, constrained_layout=True)
    lo, hi = world["k_bounds"]
    for j, (ax, name) in enumerate(
        zip(axes, ("K1 (left)", "K2 (front)", "K3 (right)"), strict=True)
    ):
        for i, run in enumerate(runs):
            trace = run["trace"]
            k = trace["k"]
            # Runs without a fuzzy planner (``adapts`` false) keep their colour index but draw
            # nothing: their K is not a factor of anything.
            if len(k) and run.get("adapts", True):
                ax.plot(
                    trace["time_s"],
                    k[:, j],
                    color=PLANNER_COLOURS[i % len(PLANNER_COLOURS)],
                    label=run["planner"],
                )
        ax.axhline(lo, color="grey", ls=":", lw=0.8)
        ax.axhline(hi, color="grey", ls=":", lw=0.8)
        ax.set_title(name)
        ax.set_xlabel("time (s)")
    axes[0].set_ylabel("K")
    axes[-1].legend(fontsize=8)
    vehicle = world["vehicle"]["name"]
    fig.suptitle(f"adaptive dimension factors · {world['scenario']['name']} · {vehicle}")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_success_by_size(
    rows: list[dict[str, Any]], suite: str, path: str | Path, lengths: dict[str, float]
) -> None:
    """Success rate with 95 % intervals against vehicle length, one line per planner."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(10.5, 5), constrained_layout=True)
    picked = [r for r in rows if r["suite"] == suite and r["vehicle"] in lengths]
    planners = list(dict.fromkeys(r["planner"] for r in picked))
    for i, p in enumerate(planners):
        pts = sorted((lengths[r["vehicle"]], r) for r in picked if r["planner"] == p)
        if not pts:
            continue
        x = np.array([a for a, _ in pts]) + 0.015 * (i - len(planners) / 2)
        y = np.array([100 * r["parked"] for _, r in pts])
        err = np.array(
            [
                [
                    100 * (r["parked"] - r["parked_ci95"][0]),
                    100 * (r["parked_ci95"][1] - r["parked"]),
                ]
                for _, r in pts
            ]
        ).T
        ax.errorbar(
            x,
            y,
            yerr=err,
            marker="o",
            ms=4,
            capsize=2,
            lw=1.2,
            color=PLANNER_COLOURS[i % len(PLANNER_COLOURS)],
            label=p,
        )
    ax.set_xlabel("vehicle length L (m): presets and size classes of random vehicles")
    ax.set_ylabel("parked (%)")
    ax.set_ylim(0, 100)
    ax.set_title(f"success rate by vehicle size · suite {suite}")
    # Beside the axes: with ten rows a legend inside covers points wherever it goes.
    ax.legend(fontsize=8, loc="center left", bbox_to_anchor=(1.01, 0.5))
    fig.savefig(path, dpi=110)
    plt.close(fig)


def plot_training_curves(
    curves: list[tuple[str, list[dict[str, float]]]], path: str | Path
) -> None:
    """Evaluation success rate and return against training steps, one line per model, with
    the success rate's 95 % interval where the curve records its evaluations' ``episodes``."""
    from adapark.bench.statistics import wilson

    plt = _plt()
    fig, (sx, rx) = plt.subplots(1, 2, figsize=(12, 4), constrained_layout=True)
    steps = [c["timesteps"] for _, curve in curves for c in curve if c["timesteps"] > 0]
    # The models' budgets differ by two orders of magnitude (a bandit's 120 k steps, a
    # per-tick policy's 24 M): on a linear axis the short curves are a vertical smear. A log
    # axis has no place for the evaluation before training (step 0): it is drawn as a hollow
    # marker at half the curve's first step, joined to it by a dotted line.
    log_x = bool(steps) and max(steps) > 20 * min(steps)
    untrained = False
    for i, (name, curve) in enumerate(curves):
        # Offset by the default bench's heuristic rows, so that a shipped model keeps the
        # colour it has in the other figures of the default bench.
        colour = PLANNER_COLOURS[(i + 5) % len(PLANNER_COLOURS)]
        if log_x:
            start = [c for c in curve if c["timesteps"] == 0]
            curve = [c for c in curve if c["timesteps"] > 0]
            if start and curve:
                untrained = True
                x = [curve[0]["timesteps"] / 2, curve[0]["timesteps"]]
                for ax, key, scale in ((sx, "success_rate", 100), (rx, "mean_return", 1)):
                    if key in start[0] and key in curve[0]:
                        y = [scale * start[0][key], scale * curve[0][key]]
                        ax.plot(x, y, color=colour, linestyle=":")
                        ax.plot(x[:1], y[:1], "o", color=colour, markerfacecolor="none")
        if not curve:
            continue
        t = [c["timesteps"] for c in curve]
        if all("success_rate" in c for c in curve):
            rate = [100 * c["success_rate"] for c in curve]
            sx.plot(t, rate, color=colour, label=name)
            if all(c.get("episodes") for c in curve):
                # 95 % Wilson intervals of each evaluation (curves that record their size).
                lo, hi = zip(
                    *(
                        wilson(round(c["success_rate"] * c["episodes"]), int(c["episodes"]))
                        for c in curve
                    ),
                    strict=True,
                )
                sx.fill_between(
                    t, [100 * v for v in lo], [100 * v for v in hi], color=colour, alpha=0.2
                )
        rx.plot(t, [c["mean_return"] for c in curve], color=colour, label=name)
    if log_x:
        sx.set_xscale("log")
        rx.set_xscale("log")
    sx.set_xlabel("environment steps")
    sx.set_ylabel("evaluation success (%)")
    rx.set_xlabel("environment steps")
    rx.set_ylabel("evaluation return")
    if untrained:
        sx.plot([], [], "o", color="grey", markerfacecolor="none", label="untrained (step 0)")
    sx.legend(fontsize=8)
    sx.set_title("training curves")
    fig.savefig(path, dpi=110)
    plt.close(fig)
