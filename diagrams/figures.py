"""Figures like the paper's Fig. 3–5: ξ_0 (faded) and ξ_T as stick figures
with arrows for the body points' motion."""

import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from incapability.models import BODY_FRAMES, TOOL_FRAME  # noqa: E402

# The arm chain drawn as a stick figure, base point first.
_CHAIN = (
    BODY_FRAMES["base"],
    "torso_lift_link",
    BODY_FRAMES["shoulder"],
    BODY_FRAMES["elbow"],
    "r_wrist_flex_link",
    TOOL_FRAME,
)
_ARROW_COLOURS = {
    "base": "tab:green",
    "shoulder": "tab:orange",
    "elbow": "tab:red",
}


def _ChainPoints(plant, context, q):
    plant.SetPositions(context, q)
    return np.array(
        [
            plant.GetFrameByName(name).CalcPoseInWorld(context).translation()
            for name in _CHAIN
        ]
    )


def ViewAxes(direction) -> tuple[int, int]:
    """The world axes to plot: the top view (x, y) for a mostly sideways
    motion, else the side view (x, z)."""
    d = np.abs(np.asarray(direction, dtype=float))
    return (0, 1) if d[1] > max(d[0], d[2]) else (0, 2)


def DrawAttempt(ax, plant, knots, x_f, x_d, title=""):
    """Draws ξ_0 faded, ξ_T solid, body-point arrows and x_f → x_d."""
    context = plant.CreateDefaultContext()
    i, j = ViewAxes(np.subtract(x_d, x_f))
    start = _ChainPoints(plant, context, knots[0])
    end = _ChainPoints(plant, context, knots[-1])
    ax.plot(start[:, i], start[:, j], "-o", color="0.6", alpha=0.5, lw=3)
    ax.plot(end[:, i], end[:, j], "-o", color="tab:blue", lw=3)
    for index, b in ((0, "base"), (2, "shoulder"), (3, "elbow")):
        delta = end[index] - start[index]
        if np.linalg.norm(delta[[i, j]]) > 1e-3:
            ax.annotate(
                "",
                xy=end[index, [i, j]],
                xytext=start[index, [i, j]],
                arrowprops=dict(arrowstyle="->", color=_ARROW_COLOURS[b], lw=2),
            )
    ax.annotate(
        "",
        xy=np.asarray(x_d)[[i, j]],
        xytext=np.asarray(x_f)[[i, j]],
        arrowprops=dict(arrowstyle="->", color="k", lw=1.5, ls="--"),
    )
    ax.plot(*np.asarray(x_f)[[i, j]], "ks", ms=6)
    ax.plot(*np.asarray(x_d)[[i, j]], "kx", ms=6)
    ax.set_aspect("equal")
    ax.set_xlabel("xyz"[i] + " (m)")
    ax.set_ylabel("xyz"[j] + " (m)")
    ax.set_title(title, fontsize=9)
    ax.grid(alpha=0.3)


def AttemptGridPng(plant, results, task, x_f, x_d, costs, distances) -> bytes:
    """One PNG: rows are costs, columns distance metrics."""
    fig, axes = plt.subplots(
        len(costs),
        len(distances),
        figsize=(4 * len(distances), 4 * len(costs)),
        squeeze=False,
    )
    for r, cost in enumerate(costs):
        for c, distance in enumerate(distances):
            ax = axes[r][c]
            result = results[task, cost, distance]
            title = f"{task}: c_{cost}, d_{distance}"
            if result.success:
                DrawAttempt(ax, plant, result.knots, x_f, x_d, title)
            else:
                ax.set_title(title + " (failed)", fontsize=9)
                ax.axis("off")
    fig.suptitle(
        f"{task}: ξ_0 (grey) and ξ_T (blue); arrows: base (green), shoulder "
        "(orange), elbow (red); dashed: x_f → x_d",
        fontsize=10,
    )
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=80)
    plt.close(fig)
    return buffer.getvalue()
