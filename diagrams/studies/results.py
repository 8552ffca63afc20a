"""Writes a study's results: Markdown beside the paper's numbers, CSV, PNG.

Everything is keyed by condition name (``analysis.CanonicalOrder``), so
the same answers give the same files whichever condition the CSVs list
first. ``RESULTS.md`` has, per measure, each condition's estimate and, in
the column after it, the paper's number for that condition when the
condition is one of the paper's (``analysis.PaperValue``); then the tests
(the paper's ANOVA beside the rank test, each with its effect size and
interval), the exclusions, the warnings and the coders' κ.
``results.csv`` has one row per (measure, condition); ``results.png``
plots the estimates with their 95 % intervals, one colour per condition
in every panel (``ConditionColours``), the paper's numbers as black marks
on the bar of their condition, and the legend below the panels.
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
    PAPER_ROLES,
    PaperRole,
    PaperValue,
    StudyResults,
)

# The paper's conditions' colours; other conditions take the rest.
_ROLE_COLOURS = {"attempt": "#1f77b4", "repeated failure": "#ff7f0e"}
_OTHER_COLOURS = ("#2ca02c", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f")
_SHARES = {"goal_top1", "goal_text", "cause_text"}


def ConditionColours(conditions) -> dict[str, str]:
    """One colour per condition, by name: the paper's two fixed, the
    others in order of name."""
    colours, others = {}, iter(_OTHER_COLOURS)
    for c in sorted(conditions):
        role = PaperRole(c)
        colours[c] = _ROLE_COLOURS[role] if role else next(others, "#000000")
    return colours


def _Number(measure: str, x: float) -> str:
    if x is None or math.isnan(x):
        return "–"
    return f"{100 * x:.0f} %" if measure in _SHARES else f"{x:.2f}"


def _Cell(measure, e) -> str:
    if e.n == 0:
        return "–"
    return (
        f"{_Number(measure, e.mean)} [{_Number(measure, e.low)}, "
        f"{_Number(measure, e.high)}] (n={e.n})"
    )


def _P(p: float) -> str:
    if math.isnan(p):
        return "–"
    return "< .0001" if p < 1e-4 else f"{p:.4f}"


def _Effect(t) -> str:
    ci = (
        f" [{t.effect_low:.2f}, {t.effect_high:.2f}]"
        if not math.isnan(t.effect_low)
        else ""
    )
    return f"{t.effect_name} = {t.effect:.2f}{ci}"


def _Test(t) -> str:
    df = f"({', '.join(map(str, t.df))})" if t.df else ""
    stat = {"ANOVA": "F", "repeated-measures ANOVA": "F"}.get(
        t.test.split(" (")[0], "stat"
    )
    return (
        f"{t.test}: {stat}{df} = {t.statistic:.2f}, p = {_P(t.p_value)}, "
        f"{_Effect(t)}"
    )


def _Head(conds):
    head = []
    for c in conds:
        head.append(c)
        if PaperRole(c):
            head.append(f"paper ({PaperRole(c)})")
    return head


def ResultsMarkdown(results: StudyResults) -> str:
    conds = results.conditions
    by_measure = {}
    for t in results.comparisons:
        by_measure.setdefault((t.measure, t.b), []).append(t)
    excluded = ", ".join(f"{v} {k}" for k, v in results.excluded.items())
    lines = [
        "# User study results",
        "",
        f"{results.num_participants} participants, {results.num_blocks} "
        f"answered tasks ({', '.join(results.tasks)}) after the "
        f"exclusions ({excluded or 'none'}). Estimates are means with 95 % "
        f"bootstrap intervals; tests compare {conds[0]!r} with each other "
        "condition. The paper's numbers (Sec. 7) stand beside the "
        "condition they belong to.",
        "",
    ]
    for w in results.warnings:
        lines += [f"> **Warning:** {w}", ""]
    lines += ["## Goal and cause recognition (between-subjects)", ""]
    head = ["measure"] + _Head(conds)
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for m, name in MEASURES.items():
        row = [name]
        for c in conds:
            row.append(_Cell(m, results.estimates[m][c]))
            if PaperRole(c):
                row.append(_Number(m, PaperValue(m, c)))
        lines.append("| " + " | ".join(row) + " |")
    lines += ["", "### Tests", ""]
    for m, name in MEASURES.items():
        for c in conds[1:]:
            for t in by_measure.get((m, c), []):
                lines.append(f"- {name}, {t.a} vs {t.b}: {_Test(t)}")
    lines += [
        "",
        "## Perception of the robot (within-subjects, 1-5)",
        "",
    ]
    head = ["statement"] + conds
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for item, by_condition in results.perception.items():
        row = [item] + [_Cell(item, by_condition[c]) for c in conds]
        lines.append("| " + " | ".join(row) + " |")
    lines += ["", "### Tests", ""]
    for item in results.perception:
        for c in conds[1:]:
            for t in by_measure.get((f"perception:{item}", c), []):
                lines.append(f"- {item}, {t.a} vs {t.b}: {_Test(t)}")
    if results.kappa:
        lines += ["", "## Open-ended answers: agreement of the coders", ""]
        for question, (kappa, n) in results.kappa.items():
            k = (
                "undefined (one code only)"
                if math.isnan(kappa)
                else f"{kappa:.2f}"
            )
            lines.append(f"- {question}: Cohen's kappa = {k} over {n} answers")
    return "\n".join(lines) + "\n"


def ResultsCsv(results: StudyResults) -> str:
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    w.writerow(
        ["measure", "condition", "mean", "ci_low", "ci_high", "n", "paper"]
    )
    table = dict(results.estimates)
    table.update({f"perception:{k}": v for k, v in results.perception.items()})
    for m, by_condition in table.items():
        for c in results.conditions:
            e = by_condition[c]
            paper = PaperValue(m, c)
            w.writerow(
                [
                    m,
                    c,
                    e.mean,
                    e.low,
                    e.high,
                    e.n,
                    "" if paper is None else paper,
                ]
            )
    w.writerow([])
    w.writerow(
        [
            "measure",
            "test",
            "a",
            "b",
            "statistic",
            "p_value",
            "effect",
            "value",
            "low",
            "high",
        ]
    )
    for t in results.comparisons:
        w.writerow(
            [
                t.measure,
                t.test,
                t.a,
                t.b,
                t.statistic,
                t.p_value,
                t.effect_name,
                t.effect,
                t.effect_low,
                t.effect_high,
            ]
        )
    return out.getvalue()


def ResultsPng(results: StudyResults) -> bytes:
    conds = results.conditions
    colours = ConditionColours(conds)
    panels = ["goal_top1", "goal_rank", "cause_rank"]
    fig, axes = plt.subplots(1, 4, figsize=(15, 4.4))
    for ax, m in zip(axes, panels, strict=False):
        es = [results.estimates[m][c] for c in conds]
        xs = list(range(len(conds)))
        ax.bar(
            xs,
            [e.mean for e in es],
            yerr=[
                [e.mean - e.low for e in es],
                [e.high - e.mean for e in es],
            ],
            capsize=5,
            color=[colours[c] for c in conds],
        )
        for x, c in zip(xs, conds, strict=True):
            paper = PaperValue(m, c)
            if paper is not None:
                ax.plot(x, paper, "k_", ms=28, mew=3)
        ax.set_xticks(xs)
        ax.set_xticklabels(conds, fontsize=8)
        ax.set_title(MEASURES[m], fontsize=10)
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
            color=colours[c],
        )
    ax.set_xticks([j + 0.4 - width / 2 for j in range(len(items))])
    ax.set_xticklabels(items, rotation=60, ha="right", fontsize=7)
    ax.set_ylim(1, 5)
    ax.set_title("perception (1-5)", fontsize=10)
    handles = [
        plt.Rectangle((0, 0), 1, 1, color=colours[c], label=c) for c in conds
    ]
    if any(PaperRole(c) for c in conds):
        handles.append(
            plt.Line2D(
                [],
                [],
                color="k",
                marker="_",
                ms=14,
                mew=3,
                ls="",
                label="paper (" + " / ".join(PAPER_ROLES) + ")",
            )
        )
    fig.legend(
        handles=handles,
        loc="lower center",
        ncol=len(handles),
        fontsize=8,
        frameon=False,
    )
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, metadata={"Software": None})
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
