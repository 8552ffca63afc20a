"""Figures of a run (a ReactionRun, simulated or read from its log): the
timeline and the body points' paths."""

import io

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from incapability.diagrams.outputs.figures import ViewAxes  # noqa: E402
from incapability.diagrams.outputs.vocabulary import (  # noqa: E402
    PHASE_SHADES,
    Rgb,
    ShortPhaseLegend,
    ShortPhaseText,
)
from incapability.diagrams.reaction_run import ReactionRun  # noqa: E402
from incapability.models import InputError  # noqa: E402
from incapability.models.robot import RobotConfig  # noqa: E402
from incapability.systems.robot_model import MakeRobotOnlyModel  # noqa: E402

# A phase narrower than this share of the time axis gets its label on a
# second (or third) row, so that neighbouring labels do not overprint.
_NARROW = 0.06


def _Png(fig) -> bytes:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=90)
    plt.close(fig)
    return buffer.getvalue()


def PhaseLabelRows(phases, span: float) -> list[int]:
    """The row (0, 1, 2) of each phase's label on the timeline: a label
    closer than ``_NARROW`` × span to the previous one on its row moves up
    a row."""
    rows, last = [], {}
    for p in phases:
        x = 0.5 * (p.start + p.end)
        row = 0
        while row < 2 and x - last.get(row, -np.inf) < _NARROW * span:
            row += 1
        last[row] = x
        rows.append(row)
    return rows


def _ShadePhases(ax, phases, label=False, baseline=False):
    span = max(p.end for p in phases) - min(p.start for p in phases)
    rows = PhaseLabelRows(phases, span)
    for p, row in zip(phases, rows, strict=True):
        ax.axvspan(p.start, p.end, color=PHASE_SHADES.get(p.kind.value, "w"))
        if label:
            ax.text(
                0.5 * (p.start + p.end),
                1.03 + 0.17 * row,
                ShortPhaseText(p.name, baseline=baseline),
                transform=ax.get_xaxis_transform(),
                ha="center",
                fontsize=7,
            )


def TimelinePng(run: ReactionRun) -> bytes:
    """Contact force, object displacement, tracking lead and the stuck flag
    over time, with the phases shaded and labelled (the labels explained
    under the plots)."""
    return _Png(TimelineFigure(run))


def TimelineFigure(run: ReactionRun):
    """The figure of ``TimelinePng`` (the caller closes it)."""
    t = run.times
    column = {
        name: run.diagnostics[:, i]
        for i, name in enumerate(run.diagnostic_names)
    }
    objects = run.object_positions
    displacement = np.linalg.norm(objects - objects[0], axis=1)
    stuck = np.asarray(run.stuck, dtype=float)
    rows = [
        ("contact force (N)", column["contact_force"]),
        ("object moved (mm)", 1000 * displacement),
        ("command ahead toward x_d (mm)", 1000 * column["lead"]),
        ("stuck", stuck),
    ]
    fig, axes = plt.subplots(len(rows), 1, figsize=(10, 7), sharex=True)
    for i, (ax, (label, y)) in enumerate(zip(axes, rows, strict=True)):
        _ShadePhases(
            ax,
            run.phases,
            label=i == 0,
            baseline=bool(run.baseline),
        )
        ax.plot(t, y, "k-", lw=1.2)
        ax.set_ylabel(label, fontsize=8)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("simulated time (s)")
    axes[-1].set_yticks([0, 1])
    baseline = f", baseline {run.baseline}" if run.baseline else ""
    fig.suptitle(f"{run.task} ({run.variant}{baseline})")
    # What the phase labels mean, under the plots.
    fig.text(
        0.5,
        0.005,
        ShortPhaseLegend(baseline=bool(run.baseline)),
        ha="center",
        va="bottom",
        fontsize=7,
        wrap=True,
    )
    fig.tight_layout(rect=(0, 0.04, 1, 1))
    return fig


# Robot-only models of the robots last asked for, by their model file.
_MODELS: dict = {}


def RobotOnlyModel(robot: RobotConfig):
    """The robot of ``robot`` alone in a plant (MakeRobotOnlyModel), kept
    for the next call with the same description."""
    key = (robot.name, robot.source_file, robot.model)
    if key not in _MODELS:
        if len(_MODELS) >= 4:
            _MODELS.pop(next(iter(_MODELS)))
        _MODELS[key] = MakeRobotOnlyModel(robot)
    return _MODELS[key]


def BodyPaths(run: ReactionRun, positions):
    """World positions of the run's robot's body points and end-effector
    over robot configurations."""
    model = RobotOnlyModel(run.robot)
    positions = np.asarray(positions, dtype=float).reshape(len(positions), -1)
    if positions.shape[1] != model.plant.num_positions():
        raise InputError(
            f"the run's positions have {positions.shape[1]} columns; its "
            f"robot {run.robot.name!r} has {model.plant.num_positions()} "
            "positions"
        )
    return model.PointPaths(positions)


def BodyPathsPng(run: ReactionRun) -> bytes:
    """The paths of base, shoulder, elbow and end-effector during the
    attempt and rewind phases, in the view that shows x_d − x_f, with the
    measured x_f and x_d marked."""
    mask = run.reacting()
    fig, ax = plt.subplots(figsize=(7, 6))
    x_f = run.FailurePoint()
    x_d = run.x_d
    i, j = ViewAxes(x_d - x_f)
    if mask.any():
        paths = BodyPaths(run, run.positions[mask])
        for b, p in paths.items():
            colour = Rgb(b) if b in ("base", "shoulder", "elbow", "ee") else "k"
            ax.plot(p[:, i], p[:, j], "-", color=colour, lw=2, label=b)
            ax.plot(p[0, i], p[0, j], "o", color=colour, ms=4)
    else:
        ax.text(
            0.5,
            0.5,
            "no attempt in this run",
            transform=ax.transAxes,
            ha="center",
        )
    for key, text in (("x_f", "where the hand got stuck"), ("x_d", "goal")):
        p = x_f if key == "x_f" else x_d
        ax.plot(
            p[i],
            p[j],
            "o",
            ms=10,
            color=Rgb(key),
            markeredgecolor=Rgb("ring"),
            markeredgewidth=2,
            label=f"{key}: {text}",
        )
    ax.annotate(
        "",
        xy=x_d[[i, j]],
        xytext=x_f[[i, j]],
        arrowprops=dict(arrowstyle="->", color=Rgb("goal_arrow"), ls="--"),
    )
    ax.set_aspect("equal")
    ax.set_xlabel("xyz"[i] + " (m)")
    ax.set_ylabel("xyz"[j] + " (m)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title(f"{run.task}: body points during attempts and rewinds")
    fig.tight_layout()
    return _Png(fig)
