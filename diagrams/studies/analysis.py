"""Analysis of the questionnaire's answers, laid out like the paper's Sec. 7.

Input: the CSVs that the page downloads (columns in ``questionnaire.py``).
The unit of the goal and cause measures is one block, a (participant,
task) pair, in the condition the participant saw; the paper's design
(Sec. 7) is between-subjects there, so conditions are compared with the
two-sided Mann-Whitney U test (ranks and 1-5 ratings are ordinal) and the
share of blocks that rank the correct goal first with Fisher's exact test
on the 2 × 2 table. The perception statements are within-subjects (each
participant rates every robot), so they are compared with the Wilcoxon
signed-rank test on the pairs of one block. (The paper reports ANOVAs; we
use the rank tests that fit ordinal data.) When participants answer
several tasks their blocks are not independent; the tests ignore that, as
a one-task-per-participant study (the paper's) does not need to.

Each estimate has a 95 % percentile bootstrap interval (resampling blocks,
``n_resamples`` draws from ``numpy.random.default_rng(seed)``).

Measures per condition: ``goal_top1`` (correct goal ranked first, share),
``goal_rank`` (its mean rank), ``cause_rank`` (the true cause's mean rank),
``goal_rating`` and ``cause_rating`` (mean 1-5 rating of the correct goal
and the true cause), and per perception statement its mean rating.
"""

import csv
import dataclasses as dc
import io
import math
from pathlib import Path

import numpy as np
from scipy import stats

from incapability.diagrams.studies.content import PERCEPTION_ITEMS
from incapability.diagrams.studies.questionnaire import CSV_COLUMNS
from incapability.models import InputError

# The paper's main study (Sec. 7): (expressive attempt, repeated failure).
PAPER = {
    "goal_top1": (0.95, 0.60),
    "goal_rank": (1.05, 1.65),
    "cause_rank": (1.98, 3.02),
}
MEASURES = {
    "goal_top1": "correct goal ranked first",
    "goal_rank": "mean rank of the correct goal",
    "cause_rank": "mean rank of the true cause",
    "goal_rating": "rating of the correct goal (1-5)",
    "cause_rating": "rating of the true cause (1-5)",
}
_RATED = {"goal_rating", "cause_rating", "perception"}
_RANKED = {"goal_rank", "cause_rank"}
_OTHER = {"goal_text", "cause_text", "video_ended"}


@dc.dataclass
class Estimate:
    """A mean over blocks with its 95 % bootstrap interval."""

    mean: float
    low: float
    high: float
    n: int


@dc.dataclass
class Comparison:
    """A test between the first condition and another one."""

    measure: str
    test: str
    a: str
    b: str
    statistic: float
    p_value: float


@dc.dataclass
class Block:
    """The answers of one participant to one task."""

    pid: str
    task: str
    condition: str
    # (question, item_index) -> value, questions of the seen condition.
    values: dict
    # (rated_condition, item_index) -> perception rating.
    perception: dict
    where: str


@dc.dataclass
class StudyResults:
    conditions: list[str]
    tasks: list[str]
    # measure -> condition -> Estimate.
    estimates: dict[str, dict[str, Estimate]]
    # perception item id -> condition -> Estimate.
    perception: dict[str, dict[str, Estimate]]
    comparisons: list[Comparison]
    num_participants: int
    num_blocks: int


def _Int(text: str, where: str, column: str, low=None, high=None) -> int:
    try:
        value = int(text)
    except ValueError:
        raise InputError(
            f"{where}: column {column!r}: expected an integer, got {text!r}"
        ) from None
    if (low is not None and value < low) or (high is not None and value > high):
        raise InputError(
            f"{where}: column {column!r}: {value} is outside [{low}, {high}]"
        )
    return value


def ReadResponses(paths) -> list[Block]:
    """The blocks of the CSV files ``paths`` (a folder: its ``*.csv``)."""
    if isinstance(paths, (str, Path)):
        paths = [paths]
    files = []
    for p in map(Path, paths):
        files += sorted(p.glob("*.csv")) if p.is_dir() else [p]
    if not files:
        raise InputError(f"no response CSV files in {list(map(str, paths))}")
    blocks: dict[tuple, Block] = {}
    for path in files:
        try:
            text = path.read_text(encoding="utf-8")
        except OSError as e:
            raise InputError(f"{path}: cannot read: {e}") from None
        reader = csv.DictReader(io.StringIO(text, newline=""))
        missing = [c for c in CSV_COLUMNS if c not in (reader.fieldnames or [])]
        if missing:
            raise InputError(f"{path}:1: missing columns {', '.join(missing)}")
        for row in reader:
            _AddRow(blocks, row, f"{path}:{reader.line_num}")
    return list(blocks.values())


def _AddRow(blocks, row, where):
    question = row["question"]
    if question not in _RATED | _RANKED | _OTHER:
        raise InputError(f"{where}: column 'question': unknown {question!r}")
    key = (row["pid"], row["task"])
    block = blocks.setdefault(
        key, Block(row["pid"], row["task"], row["condition"], {}, {}, where)
    )
    if block.condition != row["condition"]:
        raise InputError(
            f"{where}: participant {key[0]!r} task {key[1]!r} has two "
            f"conditions, {block.condition!r} and {row['condition']!r}"
        )
    if question in _OTHER:
        return
    item = _Int(row["item_index"], where, "item_index", low=0)
    if question in _RATED:
        value = _Int(row["value"], where, "value", low=1, high=5)
    else:
        value = _Int(row["value"], where, "value", low=1)
    if question == "perception":
        slot, key2 = block.perception, (row["rated_condition"], item)
    else:
        slot, key2 = block.values, (question, item)
    if key2 in slot:
        raise InputError(
            f"{where}: participant {key[0]!r} task {key[1]!r}: a second "
            f"answer to {question} item {item}"
        )
    slot[key2] = value


def BootstrapCi(values, *, seed: int, n_resamples: int = 2000) -> Estimate:
    """Mean and 95 % percentile bootstrap interval of ``values``."""
    v = np.asarray(values, dtype=float)
    if v.size == 0:
        return Estimate(math.nan, math.nan, math.nan, 0)
    rng = np.random.default_rng(seed)
    means = v[rng.integers(0, v.size, size=(n_resamples, v.size))].mean(1)
    low, high = np.percentile(means, [2.5, 97.5])
    return Estimate(float(v.mean()), float(low), float(high), int(v.size))


def BlockMeasures(block: Block) -> dict[str, float]:
    """The measures of one block (see module doc); missing answers are
    NaN."""
    v = block.values
    rank = v.get(("goal_rank", 0), math.nan)
    return dict(
        goal_top1=float(rank == 1) if not math.isnan(rank) else math.nan,
        goal_rank=rank,
        cause_rank=v.get(("cause_rank", 0), math.nan),
        goal_rating=v.get(("goal_rating", 0), math.nan),
        cause_rating=v.get(("cause_rating", 0), math.nan),
    )


def _Finite(values):
    return [x for x in values if not math.isnan(x)]


def AnalyzeResponses(
    responses, *, conditions=None, seed: int = 0, n_resamples: int = 2000
) -> StudyResults:
    """Reads the response CSVs (files or folders) and computes the module
    doc's estimates and tests. ``conditions`` orders them (the first is
    compared with each other one); default: order of appearance."""
    blocks = ReadResponses(responses)
    seen = list(dict.fromkeys(b.condition for b in blocks))
    conditions = list(conditions or seen)
    measures = {c: {m: [] for m in MEASURES} for c in conditions}
    for b in blocks:
        if b.condition not in measures:
            raise InputError(
                f"{b.where}: condition {b.condition!r} is not one of "
                f"{', '.join(conditions)}"
            )
        for m, x in BlockMeasures(b).items():
            measures[b.condition][m].append(x)
    estimates = {
        m: {
            c: BootstrapCi(
                _Finite(measures[c][m]), seed=seed, n_resamples=n_resamples
            )
            for c in conditions
        }
        for m in MEASURES
    }
    comparisons = []
    a = conditions[0]
    for b in conditions[1:]:
        for m in MEASURES:
            x, y = _Finite(measures[a][m]), _Finite(measures[b][m])
            if not x or not y:
                continue
            if m == "goal_top1":
                table = [[sum(x), len(x) - sum(x)], [sum(y), len(y) - sum(y)]]
                r = stats.fisher_exact(table)
                comparisons.append(
                    Comparison(m, "Fisher exact", a, b, r.statistic, r.pvalue)
                )
            else:
                r = stats.mannwhitneyu(x, y, alternative="two-sided")
                comparisons.append(
                    Comparison(m, "Mann-Whitney U", a, b, r.statistic, r.pvalue)
                )
    perception, pc = _Perception(blocks, conditions, seed, n_resamples)
    return StudyResults(
        conditions=conditions,
        tasks=sorted({b.task for b in blocks}),
        estimates=estimates,
        perception=perception,
        comparisons=comparisons + pc,
        num_participants=len({b.pid for b in blocks}),
        num_blocks=len(blocks),
    )


def _Perception(blocks, conditions, seed, n_resamples):
    estimates, comparisons = {}, []
    for i, (item, _) in enumerate(PERCEPTION_ITEMS):
        ratings = {
            c: [b.perception.get((c, i)) for b in blocks] for c in conditions
        }
        estimates[item] = {
            c: BootstrapCi(
                [r for r in ratings[c] if r is not None],
                seed=seed,
                n_resamples=n_resamples,
            )
            for c in conditions
        }
        a = conditions[0]
        for b in conditions[1:]:
            pairs = [
                (x, y)
                for x, y in zip(ratings[a], ratings[b], strict=True)
                if x is not None and y is not None
            ]
            d = [x - y for x, y in pairs]
            if not any(d):
                continue
            r = stats.wilcoxon([x for x, _ in pairs], [y for _, y in pairs])
            comparisons.append(
                Comparison(
                    f"perception:{item}",
                    "Wilcoxon signed-rank",
                    a,
                    b,
                    float(r.statistic),
                    float(r.pvalue),
                )
            )
    return estimates, comparisons
