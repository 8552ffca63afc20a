"""`incapability bench report`: rates with confidence intervals, their
distributions, the worst cases and a comparison with another result set.

A rate is k successes of n rows with its 95 % Wilson score interval

    (p̂ + z²/2n ± z √(p̂(1 − p̂)/n + z²/4n²)) / (1 + z²/n),   z = 1.96,

which stays inside [0, 1] and is sensible for k = 0 or k = n (unlike
p̂ ± z √(p̂(1 − p̂)/n)). The issue's targets are listed beside each rate.
A job that failed counts against its rate (a crashed plan is not a plan).
"""

import dataclasses as dc
import io
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from incapability.diagrams.bench.results import (  # noqa: E402
    LoadResultsCsv,
)
from incapability.diagrams.bench.runner import RESULTS_CSV  # noqa: E402
from incapability.diagrams.outputs.io import WriteAtomically  # noqa: E402

Z_95 = 1.959964
# Hand drift allowed during the attempts, m (issue 14).
DRIFT_LIMIT = 0.005
# A hand this far from x_f when the task phase begins did not get there, m.
APPROACH_LIMIT = 0.02
# How many rows each worst-case list shows.
WORST = 8


def Wilson(k: int, n: int, z: float = Z_95) -> tuple[float, float]:
    """The Wilson score interval of k successes in n trials (module doc);
    (nan, nan) for n = 0."""
    if n == 0:
        return math.nan, math.nan
    p = k / n
    center = p + z * z / (2 * n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    scale = 1 + z * z / n
    return max(0.0, (center - half) / scale), min(1.0, (center + half) / scale)


@dc.dataclass
class Rate:
    """k of n rows, and the Wilson interval."""

    name: str
    k: int
    n: int
    # The target, as text ("≥ 95 %"), or "".
    target: str = ""

    @property
    def p(self) -> float:
        return self.k / self.n if self.n else math.nan

    def Text(self) -> str:
        if not self.n:
            return "–"
        lo, hi = Wilson(self.k, self.n)
        return (
            f"{self.k}/{self.n} = {100 * self.p:.1f} % "
            f"[{100 * lo:.1f}, {100 * hi:.1f}]"
        )


def _Ok(row) -> bool:
    return row["status"] == "ok"


def _Plan(rows):
    return [
        r
        for r in rows
        if r["variant"] == "plan" and not r["reason"].startswith("unreach")
    ]


# name -> (target, rows it counts, the success predicate).
METRICS = {
    "plan success (of reachable)": (
        "≥ 95 %",
        _Plan,
        lambda r: _Ok(r) and bool(r["plan_success"]),
    ),
    "observer top-1, planned motion": (
        "≥ 90 %",
        lambda rows: [r for r in _Plan(rows) if r["plan_success"]],
        lambda r: bool(r["observer_top1"]),
    ),
    "legibility observer top-1, planned motion": (
        "",
        lambda rows: [r for r in _Plan(rows) if r["plan_success"]],
        lambda r: bool(r["legibility_top1"]),
    ),
    "observer top-1, attempts seen": (
        "",
        lambda rows: [
            r for r in rows if r["variant"] == "incapable" and _Ok(r)
        ],
        lambda r: bool(r["observer_top1"]),
    ),
    "incapable detected": (
        "100 %",
        lambda rows: [r for r in rows if r["variant"] == "incapable"],
        lambda r: _Ok(r) and bool(r["detected"]),
    ),
    "capable not detected": (
        "100 %",
        lambda rows: [r for r in rows if r["variant"] == "capable"],
        lambda r: _Ok(r) and r["detected"] is False,
    ),
    "hand drift ≤ 5 mm": (
        "≥ 99 %",
        lambda rows: [
            r
            for r in rows
            if r["variant"] == "incapable" and r["hand_drift_m"] is not None
        ],
        lambda r: r["hand_drift_m"] <= DRIFT_LIMIT,
    ),
    "incapable: object stays": (
        "100 %",
        lambda rows: [
            r for r in rows if r["variant"] == "incapable" and _Ok(r)
        ],
        lambda r: bool(r["physics_ok"]),
    ),
    "capable: task done": (
        "100 %",
        lambda rows: [r for r in rows if r["variant"] == "capable"],
        lambda r: _Ok(r) and bool(r["physics_ok"]),
    ),
    "reactions that reached x_f (< 2 cm)": (
        "",
        lambda rows: [r for r in rows if r["approach_error_m"] is not None],
        lambda r: r["approach_error_m"] < APPROACH_LIMIT,
    ),
    "jobs without error": (
        "",
        lambda rows: rows,
        _Ok,
    ),
}


def Rates(rows) -> list[Rate]:
    out = []
    for name, (target, select, success) in METRICS.items():
        chosen = select(rows)
        out.append(
            Rate(
                name, sum(bool(success(r)) for r in chosen), len(chosen), target
            )
        )
    return out


def _Table(head, body) -> str:
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in body]
    return "\n".join(lines) + "\n"


def RatesMarkdown(rows) -> str:
    return _Table(
        ["rate", "k/n = rate [95 % Wilson CI]", "target"],
        [[r.name, r.Text(), r.target] for r in Rates(rows)],
    )


def _GroupTable(rows, key: str) -> str:
    groups = sorted({r[key] for r in rows})
    names = list(METRICS)[:6]
    body = []
    for g in groups:
        rates = Rates([r for r in rows if r[key] == g])
        body.append([g] + [rates[i].Text() for i in range(len(names))])
    return _Table([key] + names, body)


def _Hist(ax, values, title, unit, limit=None):
    values = [v for v in values if v is not None and math.isfinite(v)]
    ax.set_title(title, fontsize=9)
    ax.set_xlabel(unit, fontsize=8)
    if values:
        ax.hist(values, bins=30, color="#4c72b0")
    if limit is not None:
        ax.axvline(limit, color="#c44e52", linestyle="--", linewidth=1)


def DistributionsPng(rows) -> bytes:
    """Histograms of the measured quantities (all families)."""
    fig, axes = plt.subplots(2, 3, figsize=(12, 6.5))

    def Column(variant, name, scale=1.0):
        return [
            scale * r[name]
            for r in rows
            if r["variant"] == variant and r[name] is not None
        ]

    _Hist(axes[0, 0], Column("plan", "plan_time_s"), "plan solve time", "s")
    _Hist(
        axes[0, 1],
        Column("plan", "mean_cos"),
        "plan: cos(mean body motion, x_d − x_f)",
        "cos",
    )
    _Hist(
        axes[0, 2],
        Column("plan", "observer_p"),
        "observer P(true goal), planned",
        "probability",
    )
    _Hist(
        axes[1, 0],
        Column("incapable", "latency_s"),
        "incapable: detection latency",
        "s",
    )
    _Hist(
        axes[1, 1],
        Column("incapable", "hand_drift_m", 1000.0),
        "incapable: hand drift in the attempts",
        "mm",
        limit=1000 * DRIFT_LIMIT,
    )
    _Hist(
        axes[1, 2],
        Column("capable", "final_error_m", 100.0),
        "capable: final |hand − x_d|",
        "cm",
    )
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=90)
    plt.close(fig)
    return buffer.getvalue()


def _Cases(rows, title, select, sort=None, describe=None) -> list[str]:
    chosen = [r for r in rows if select(r)]
    if sort is not None:
        chosen.sort(key=sort)
    if not chosen:
        return []
    lines = [f"### {title} ({len(chosen)})\n"]
    for r in chosen[:WORST]:
        what = describe(r) if describe else r["reason"]
        lines.append(
            f"- `{r['task_id']}` {r['variant']} ({r['family']}, "
            f"{r['direction']}): {what}  \n  `{r['command']}`"
        )
    return lines + [""]


def _Mm(x) -> str:
    return "–" if x is None else f"{1000 * x:.1f} mm"


def WorstCasesMarkdown(rows) -> str:
    lines = []
    lines += _Cases(rows, "Jobs that failed", lambda r: not _Ok(r))
    lines += _Cases(
        rows,
        "Plans that failed",
        lambda r: r["variant"] == "plan" and _Ok(r) and not r["plan_success"],
        describe=lambda r: r["plan_status"],
    )
    lines += _Cases(
        rows,
        "Plans the observer misreads (lowest P(true goal) first)",
        lambda r: r["variant"] == "plan" and r["observer_top1"] is False,
        sort=lambda r: r["observer_p"],
        describe=lambda r: (
            f"P(true goal) {r['observer_p']:.2f}, mean cos {r['mean_cos']:+.2f}"
        ),
    )
    lines += _Cases(
        rows,
        "Incapable variants not detected",
        lambda r: r["variant"] == "incapable" and _Ok(r) and not r["detected"],
        describe=lambda r: f"object moved {_Mm(r['object_moved_m'])}",
    )
    lines += _Cases(
        rows,
        "Capable variants detected as stuck",
        lambda r: r["variant"] == "capable" and _Ok(r) and r["detected"],
        describe=lambda r: (
            f"after {r['latency_s']:.2f} s; object moved "
            f"{_Mm(r['object_moved_m'])}"
        ),
    )
    lines += _Cases(
        rows,
        f"Hand drift above {1000 * DRIFT_LIMIT:.0f} mm (largest first)",
        lambda r: (r["hand_drift_m"] or 0.0) > DRIFT_LIMIT,
        sort=lambda r: -r["hand_drift_m"],
        describe=lambda r: (
            f"drift {_Mm(r['hand_drift_m'])}, slip {_Mm(r['slip_m'])}"
        ),
    )
    lines += _Cases(
        rows,
        f"Approach blocked: the hand {100 * APPROACH_LIMIT:.0f} cm or more "
        "from x_f when the task began (largest first)",
        lambda r: (r["approach_error_m"] or 0.0) >= APPROACH_LIMIT,
        sort=lambda r: -r["approach_error_m"],
        describe=lambda r: f"{_Mm(r['approach_error_m'])} from x_f",
    )
    lines += _Cases(
        rows,
        "Physics not as intended",
        lambda r: r["variant"] != "plan" and _Ok(r) and not r["physics_ok"],
        describe=lambda r: (
            f"object moved {_Mm(r['object_moved_m'])}, final "
            f"error {_Mm(r['final_error_m'])}, detected {r['detected']}"
        ),
    )
    return "\n".join(lines) or "No failures.\n"


_FLIPS = ("status", "plan_success", "observer_top1", "detected", "physics_ok")


def ComparisonMarkdown(rows, other_rows, name: str, other: str) -> str:
    """The rates of two result sets side by side, and the rows whose
    outcome changed (by task and variant)."""
    a, b = Rates(rows), Rates(other_rows)
    body = []
    for x, y in zip(a, b, strict=True):
        delta = f"{100 * (x.p - y.p):+.1f} pp" if x.n and y.n else "–"
        body.append([x.name, x.Text(), y.Text(), delta])
    lines = [
        _Table(["rate", f"this ({name})", f"against ({other})", "Δ"], body)
    ]
    before = {(r["task_id"], r["variant"]): r for r in other_rows}
    changes = []
    for r in rows:
        old = before.get((r["task_id"], r["variant"]))
        if old is None:
            continue
        for column in _FLIPS:
            if r[column] != old[column]:
                changes.append(
                    [
                        r["task_id"],
                        r["variant"],
                        column,
                        old[column],
                        r[column],
                    ]
                )
    common = len(set(before) & {(r["task_id"], r["variant"]) for r in rows})
    lines.append(
        f"\n{common} rows in both; {len(changes)} changed outcomes"
        f"{' (first 40)' if len(changes) > 40 else ''}:\n\n"
    )
    if changes:
        lines.append(
            _Table(
                ["task", "variant", "column", "against", "this"], changes[:40]
            )
        )
    return "".join(lines)


def WhatRanMarkdown(rows) -> str:
    """Which jobs the rows hold, per variant: its rows, and per family how
    many (a run of some variants or families, ``bench run --variants
    --families`` or ``--reaction-sample``, gives rates of those only)."""
    families = sorted({r["family"] for r in rows})
    lines = []
    for variant in sorted({r["variant"] for r in rows}):
        mine = [r for r in rows if r["variant"] == variant]
        counts = {f: sum(r["family"] == f for r in mine) for f in families}
        per_family = ", ".join(f"{f} {n}" for f, n in counts.items())
        lines.append(f"- {variant}: {len(mine)} ({per_family})")
    return "Rows per variant (per family):\n\n" + "\n".join(lines) + "\n"


def MakeBenchReport(folder, out, *, against=None) -> Path:
    """Writes out/REPORT.md, out/rates.csv and out/distributions.png from
    folder/results.csv (and against/results.csv); returns REPORT.md."""
    folder, out = Path(folder), Path(out)
    rows = LoadResultsCsv(folder / RESULTS_CSV)
    other_rows = (
        LoadResultsCsv(Path(against) / RESULTS_CSV) if against else None
    )
    md = [
        f"# Benchmark report: {folder}\n",
        f"{len({r['task_id'] for r in rows})} tasks, {len(rows)} rows. "
        "Rates are k/n with the 95 % Wilson interval; a failed job counts "
        "against its rate. Commands run from the bench folder.\n",
        WhatRanMarkdown(rows),
        "## Rates\n",
        RatesMarkdown(rows),
        "\n## Per family\n",
        _GroupTable(rows, "family"),
        "\n## Per direction\n",
        _GroupTable(rows, "direction"),
        "\n## Distributions\n",
        "![distributions](distributions.png)\n",
        "\n## Worst cases\n",
        WorstCasesMarkdown(rows),
    ]
    if other_rows is not None:
        md += [
            f"\n## Against {against}\n",
            ComparisonMarkdown(rows, other_rows, str(folder), str(against)),
        ]
    csv_lines = ["rate,k,n,p,ci_low,ci_high,target"]
    for r in Rates(rows):
        lo, hi = Wilson(r.k, r.n)
        csv_lines.append(
            f"{r.name},{r.k},{r.n},{r.p:.4f},{lo:.4f},{hi:.4f},{r.target}"
        )
    WriteAtomically(out / "rates.csv", "\n".join(csv_lines) + "\n")
    WriteAtomically(out / "distributions.png", DistributionsPng(rows))
    return WriteAtomically(out / "REPORT.md", "\n".join(md))
