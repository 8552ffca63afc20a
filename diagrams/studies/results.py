"""Writes a study's results: Markdown beside the paper's numbers, CSV, PNG.

``RESULTS.md`` lays the goal and cause measures out as the paper's Sec. 7
reports them, with the paper's own numbers in the last columns (the first
condition is taken to be the paper's expressive attempt, the second its
repeated failure), then the perception statements. ``results.csv`` has one
row per (measure, condition); ``results.png`` plots the estimates with
their 95 % intervals and the paper's numbers as black marks.
"""

import csv
import io
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from incapability.diagrams.outputs.io import WriteAtomically  # noqa: E402
from incapability.diagrams.studies.analysis import (  # noqa: E402
    MEASURES,
    PAPER,
    StudyResults,
)


def _Number(measure: str, x: float) -> str:
    if math.isnan(x):
        return "–"
    return f"{100 * x:.0f} %" if measure == "goal_top1" else f"{x:.2f}"


def _Cell(measure, e) -> str:
    if e.n == 0:
        return "–"
    return (
        f"{_Number(measure, e.mean)} [{_Number(measure, e.low)}, "
        f"{_Number(measure, e.high)}] (n={e.n})"
    )


def _P(p: float) -> str:
    return "< .0001" if p < 1e-4 else f"{p:.4f}"


def ResultsMarkdown(results: StudyResults) -> str:
    conds = results.conditions
    tests = {(c.measure, c.b): c for c in results.comparisons}
    lines = [
        "# User study results",
        "",
        f"{results.num_participants} participants, {results.num_blocks} "
        f"answered tasks ({', '.join(results.tasks)}). Estimates are means "
        "with 95 % bootstrap intervals; tests compare "
        f"{conds[0]!r} with each other condition.",
        "",
        "## Goal and cause recognition (between-subjects)",
        "",
    ]
    head = ["measure"] + conds
    head += [f"test vs {c}" for c in conds[1:]]
    head += ["paper: attempt", "paper: repeated failure"]
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for m, name in MEASURES.items():
        row = [name] + [_Cell(m, results.estimates[m][c]) for c in conds]
        for c in conds[1:]:
            t = tests.get((m, c))
            row.append(f"{t.test}, p = {_P(t.p_value)}" if t else "–")
        paper = PAPER.get(m)
        row += [_Number(m, v) for v in paper] if paper else ["–", "–"]
        lines.append("| " + " | ".join(row) + " |")
    lines += [
        "",
        "## Perception of the robot (within-subjects, 1-5)",
        "",
    ]
    head = ["statement"] + conds + [f"test vs {c}" for c in conds[1:]]
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for item, by_condition in results.perception.items():
        row = [item] + [_Cell(item, by_condition[c]) for c in conds]
        for c in conds[1:]:
            t = tests.get((f"perception:{item}", c))
            row.append(f"{t.test}, p = {_P(t.p_value)}" if t else "–")
        lines.append("| " + " | ".join(row) + " |")
    return "\n".join(lines) + "\n"


def ResultsCsv(results: StudyResults) -> str:
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    w.writerow(["measure", "condition", "mean", "ci_low", "ci_high", "n"])
    table = dict(results.estimates)
    table.update({f"perception:{k}": v for k, v in results.perception.items()})
    for m, by_condition in table.items():
        for c, e in by_condition.items():
            w.writerow([m, c, e.mean, e.low, e.high, e.n])
    w.writerow([])
    w.writerow(["measure", "test", "a", "b", "statistic", "p_value"])
    for t in results.comparisons:
        w.writerow([t.measure, t.test, t.a, t.b, t.statistic, t.p_value])
    return out.getvalue()


def ResultsPng(results: StudyResults) -> bytes:
    conds = results.conditions
    panels = ["goal_top1", "goal_rank", "cause_rank"]
    fig, axes = plt.subplots(1, 4, figsize=(15, 3.8))
    for ax, m in zip(axes, panels, strict=False):
        es = [results.estimates[m][c] for c in conds]
        means = [e.mean for e in es]
        err = [
            [e.mean - e.low for e in es],
            [e.high - e.mean for e in es],
        ]
        ax.bar(
            conds, means, yerr=err, capsize=5, color=["tab:blue", "tab:gray"]
        )
        for k, v in enumerate(PAPER[m][: len(conds)]):
            ax.plot(k, v, "k_", ms=28, mew=3, label="paper" if k == 0 else None)
        ax.set_title(MEASURES[m])
        ax.legend(loc="best", fontsize=8)
    ax = axes[3]
    items = list(results.perception)
    width = 0.8 / len(conds)
    for k, c in enumerate(conds):
        es = [results.perception[i][c] for i in items]
        xs = [j + k * width for j in range(len(items))]
        ax.bar(
            xs,
            [e.mean for e in es],
            width,
            yerr=[[e.mean - e.low for e in es], [e.high - e.mean for e in es]],
            capsize=2,
            label=c,
        )
    ax.set_xticks([j + 0.4 - width / 2 for j in range(len(items))])
    ax.set_xticklabels(items, rotation=60, ha="right", fontsize=7)
    ax.set_ylim(1, 5)
    ax.set_title("perception (1-5)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    plt.close(fig)
    return buf.getvalue()


def WriteResults(results: StudyResults, out_dir) -> dict[str, Path]:
    """Writes RESULTS.md, results.csv and results.png atomically; returns
    their paths by kind."""
    out_dir = Path(out_dir)
    return dict(
        markdown=WriteAtomically(
            out_dir / "RESULTS.md", ResultsMarkdown(results)
        ),
        csv=WriteAtomically(out_dir / "results.csv", ResultsCsv(results)),
        png=WriteAtomically(out_dir / "results.png", ResultsPng(results)),
    )
