"""Figures like the paper's Fig. 3–5: ξ_0 (faded) and ξ_T as stick figures
with arrows for the body points' motion."""

import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

_ARROW_COLOURS = ("tab:green", "tab:orange", "tab:red", "tab:purple")


def _ChainPoints(robot_model, q):
    """The stick figure: the body points in order, then the end-effector."""
    paths = robot_model.PointPaths([q])
    return np.array([p[0] for p in paths.values()])


def ViewAxes(direction) -> tuple[int, int]:
    """The world axes to plot: the top view (x, y) for a mostly sideways
    motion, else the side view (x, z)."""
    d = np.abs(np.asarray(direction, dtype=float))
    return (0, 1) if d[1] > max(d[0], d[2]) else (0, 2)


def DrawAttempt(ax, robot_model, knots, x_f, x_d, title=""):
    """Draws ξ_0 faded, ξ_T solid, body-point arrows and x_f → x_d."""
    i, j = ViewAxes(np.subtract(x_d, x_f))
    start = _ChainPoints(robot_model, knots[0])
    end = _ChainPoints(robot_model, knots[-1])
    ax.plot(start[:, i], start[:, j], "-o", color="0.6", alpha=0.5, lw=3)
    ax.plot(end[:, i], end[:, j], "-o", color="tab:blue", lw=3)
    for index in range(len(robot_model.body_point_names())):
        delta = end[index] - start[index]
        if np.linalg.norm(delta[[i, j]]) > 1e-3:
            colour = _ARROW_COLOURS[index % len(_ARROW_COLOURS)]
            ax.annotate(
                "",
                xy=end[index, [i, j]],
                xytext=start[index, [i, j]],
                arrowprops=dict(arrowstyle="->", color=colour, lw=2),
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


def AttemptGridPng(
    robot_model, results, task, x_f, x_d, costs, distances
) -> bytes:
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
                DrawAttempt(ax, robot_model, result.knots, x_f, x_d, title)
            else:
                ax.set_title(title + " (failed)", fontsize=9)
                ax.axis("off")
    arrows = ", ".join(
        f"{b} ({_ARROW_COLOURS[k % len(_ARROW_COLOURS)][4:]})"
        for k, b in enumerate(robot_model.body_point_names())
    )
    fig.suptitle(
        f"{task}: ξ_0 (grey) and ξ_T (blue); arrows: {arrows}; dashed: "
        "x_f → x_d",
        fontsize=10,
    )
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=80)
    plt.close(fig)
    return buffer.getvalue()


def _NearlyFlat(values: np.ndarray) -> str:
    """ "from a to b" over the finite values, for a title."""
    finite = values[np.isfinite(values)]
    if finite.size == 0:
        return "no plan solved"
    return f"from {finite.min():.3f} to {finite.max():.3f}"


def _HeatMap(ax, grid, values, title, cmap, vmin, vmax, fmt):
    """One λ × α table as coloured cells with its numbers written in."""
    colours = plt.get_cmap(cmap).with_extremes(bad="0.85")
    image = ax.imshow(
        np.ma.masked_invalid(values),
        cmap=colours,
        vmin=vmin,
        vmax=vmax,
        origin="lower",
        aspect="auto",
    )
    for i in range(values.shape[0]):
        for j in range(values.shape[1]):
            value = values[i, j]
            if np.isfinite(value):
                r, g, b, _ = colours(image.norm(value))
                light = 0.299 * r + 0.587 * g + 0.114 * b > 0.5
                text, colour = format(value, fmt), "k" if light else "w"
            else:
                text, colour = "failed", "k"
            ax.text(j, i, text, ha="center", va="center", color=colour)
    ax.set_xticks(range(len(grid.alphas)), [f"{a:g}" for a in grid.alphas])
    ax.set_yticks(range(len(grid.lambdas)), [f"{v:g}" for v in grid.lambdas])
    ax.set_xlabel("α")
    ax.set_ylabel("λ")
    ax.set_title(title, fontsize=10)
    ax.figure.colorbar(image, ax=ax, shrink=0.9)


# Size of SweepPng's figure, inches, and its resolution, dots per inch.
SWEEP_FIGSIZE = (10.0, 4.5)
SWEEP_DPI = 80


def SweepPng(grid) -> bytes:
    """One PNG of a λ × α sweep (a comparison.SweepGrid): left, the length
    of the mean body-point motion m̄ from ξ_0 to ξ_T (m); right, its
    alignment cos(m̄, x_d − x_f). The colour scales are fixed (0 to the
    largest motion; −1 to 1) so that a flat grid looks flat, and every cell
    has its number written in."""
    fig, (left, right) = plt.subplots(1, 2, figsize=SWEEP_FIGSIZE)
    largest = np.nanmax(grid.magnitude, initial=0.0)
    _HeatMap(
        left,
        grid,
        grid.magnitude,
        f"|mean body-point motion| (m), {_NearlyFlat(grid.magnitude)}",
        "viridis",
        0.0,
        max(largest, 1e-3),
        ".3f",
    )
    _HeatMap(
        right,
        grid,
        grid.alignment,
        f"cos with x_d − x_f, {_NearlyFlat(grid.alignment)}",
        "RdBu",
        -1.0,
        1.0,
        "+.2f",
    )
    fig.suptitle(
        f"{grid.task}: c_{grid.cost}, d_{grid.distance}, per λ × α "
        "(paper Sec. 4.1)",
        fontsize=11,
    )
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=SWEEP_DPI)
    plt.close(fig)
    return buffer.getvalue()
