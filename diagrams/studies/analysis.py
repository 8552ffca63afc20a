"""Analysis of the questionnaire's answers, laid out like the paper's Sec. 7.

Input: the CSVs that the page downloads or ``study serve`` stores (columns
in ``questionnaire.py``), each read through the one reader of user files
(``models.user_files``: size bound, UTF-8, errors name file and line).

Conditions are keyed by name everywhere: their order is the order given,
else a canonical one (the paper's attempt, then its repeated failure, then
the others by name), never the order in which the files list them, so the
same answers give the same tables and figure. ``PaperRole`` says which of
the paper's two conditions a name is (``expressive``/``attempt``,
``repeated-failure``/``repeated_failure``); the paper's numbers sit beside
that condition only.

Exclusions (counted in ``StudyResults.excluded``): a participant who
failed an attention check (``attention`` rows: the point chosen is not
the one instructed), or a block whose video was not played to its end
(no ``video_ended`` = 1 row), is left out of every estimate and test.

The unit of the goal and cause measures is one block, a (participant,
task) pair, in the condition the participant saw (between-subjects).
Tests, each with an effect size and its 95 % interval:

- the paper's ANOVA (statsmodels): ``value ~ C(condition)``, plus
  ``+ C(task)`` when there are several tasks (the paper's "two-way
  ANOVA"), type II sums of squares; effect size partial η²;
- beside it the rank test that fits ordinal data: two-sided Mann-Whitney
  U, effect size the rank-biserial correlation r = 2U / (n_a n_b) − 1
  (r > 0: the first condition's values are larger);
- the share of blocks ranking the correct goal first, and of open-ended
  answers coded correct, with Fisher's exact test (effect: odds ratio).

The perception statements are within-subjects: the paper's
repeated-measures ANOVA (statsmodels ``AnovaRM``, one mean per
participant and robot), beside the Wilcoxon signed-rank test with the
matched-pairs rank-biserial correlation.

Intervals: means and effect sizes have 95 % percentile bootstrap
intervals (resampling blocks, or participants for within-subjects,
``n_resamples`` draws from ``numpy.random.default_rng(seed)``).

Open-ended answers are coded by keyword as the paper did
(``content.GOAL_KEYWORDS``, ``CAUSE_KEYWORDS``: every keyword, or a
synonym, must occur); with a second coder's file (columns ``pid``,
``task``, ``question``, ``code`` 0/1) Cohen's κ of the two codings is
reported.

When a condition has fewer blocks than the power estimate for the paper's
effects (``design.NeededPerCondition``) the results carry a warning.
"""

import csv
import dataclasses as dc
import io
import math
import re
from pathlib import Path

import numpy as np
from scipy import stats

from incapability.diagrams.studies import design
from incapability.diagrams.studies.content import (
    CAUSE_KEYWORDS,
    GOAL_KEYWORDS,
    PERCEPTION_ITEMS,
)
from incapability.diagrams.studies.questionnaire import CSV_COLUMNS
from incapability.models import InputError
from incapability.models.user_files import DecodeUserBytes, ReadUserText

# The paper's main study (Sec. 7): (expressive attempt, repeated failure).
PAPER = {
    "goal_top1": (0.95, 0.60),
    "goal_rank": (1.05, 1.65),
    "cause_rank": (1.98, 3.02),
}
# The paper's conditions, and the names a study may give them.
PAPER_ROLES = ("attempt", "repeated failure")
_ROLE_NAMES = {
    "attempt": "attempt",
    "expressive": "attempt",
    "repeated_failure": "repeated failure",
    "repeated-failure": "repeated failure",
}
MEASURES = {
    "goal_top1": "correct goal ranked first",
    "goal_rank": "mean rank of the correct goal",
    "goal_rating": "rating of the correct goal (1-5)",
    "goal_text": "open-ended goal coded correct",
    "cause_rank": "mean rank of the true cause",
    "cause_rating": "rating of the true cause (1-5)",
    "cause_text": "open-ended cause coded correct",
}
_SHARES = {"goal_top1", "goal_text", "cause_text"}
_RATED = {"goal_rating", "cause_rating", "perception"}
_RANKED = {"goal_rank", "cause_rank"}
_TEXT = {"goal_text", "cause_text"}
_OTHER = {"video_ended", "attention", "meta"}
QUESTIONS = _RATED | _RANKED | _TEXT | _OTHER
# The largest answers file read, bytes (one participant is ~20 KB).
MAX_ANSWERS_BYTES = 4 << 20


def PaperRole(condition: str) -> str | None:
    """Which of the paper's conditions ``condition`` names, or None."""
    return _ROLE_NAMES.get(condition)


def PaperValue(measure: str, condition: str) -> float | None:
    """The paper's number for ``measure`` in ``condition``, if any."""
    role = PaperRole(condition)
    if role is None or measure not in PAPER:
        return None
    return PAPER[measure][PAPER_ROLES.index(role)]


def CanonicalOrder(conditions) -> list[str]:
    """The paper's attempt, then its repeated failure, then the others by
    name: an order that does not depend on the files."""

    def Key(c):
        role = PaperRole(c)
        return (PAPER_ROLES.index(role) if role else len(PAPER_ROLES), c)

    return sorted(set(conditions), key=Key)


@dc.dataclass
class Estimate:
    """A mean over blocks with its 95 % bootstrap interval."""

    mean: float
    low: float
    high: float
    n: int


@dc.dataclass
class Comparison:
    """A test of ``a`` against ``b`` on ``measure``, with its effect
    size and that effect's 95 % interval."""

    measure: str
    test: str
    a: str
    b: str
    statistic: float
    p_value: float
    effect_name: str = ""
    effect: float = math.nan
    effect_low: float = math.nan
    effect_high: float = math.nan
    # Degrees of freedom (ANOVA: effect, error).
    df: tuple = ()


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
    # question ("goal_text", "cause_text") -> the answer.
    texts: dict = dc.field(default_factory=dict)
    # Conditions whose video was played to its end.
    watched: set = dc.field(default_factory=set)
    # page -> (instructed point, point chosen).
    attention: dict = dc.field(default_factory=dict)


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
    # reason -> number of participants (or blocks) left out.
    excluded: dict = dc.field(default_factory=dict)
    warnings: list = dc.field(default_factory=list)
    # question -> (κ, number of answers both coders coded).
    kappa: dict = dc.field(default_factory=dict)


def _Int(text: str, where: str, column: str, low=None, high=None) -> int:
    try:
        value = int(text)
    except (TypeError, ValueError):
        raise InputError(
            f"{where}: column {column!r}: expected an integer, got {text!r}"
        ) from None
    if (low is not None and value < low) or (high is not None and value > high):
        raise InputError(
            f"{where}: column {column!r}: {value} is outside [{low}, {high}]"
        )
    return value


def _Files(paths) -> list[Path]:
    if isinstance(paths, (str, Path)):
        paths = [paths]
    files = []
    for p in map(Path, paths):
        files += sorted(p.glob("*.csv")) if p.is_dir() else [p]
    if not files:
        raise InputError(f"no response CSV files in {list(map(str, paths))}")
    return files


def ParseResponses(text: str, *, where: str, blocks=None) -> dict:
    """The blocks of one answers CSV's text, added to ``blocks`` (keyed by
    (pid, task)); errors name ``where`` and the line."""
    blocks = {} if blocks is None else blocks
    reader = csv.DictReader(io.StringIO(text, newline=""))
    try:
        fields = reader.fieldnames or []
        missing = [c for c in CSV_COLUMNS if c not in fields]
        if missing:
            raise InputError(f"{where}:1: missing columns {', '.join(missing)}")
        for row in reader:
            if None in row or any(v is None for v in row.values()):
                raise InputError(
                    f"{where}:{reader.line_num}: expected {len(fields)} columns"
                )
            _AddRow(blocks, row, f"{where}:{reader.line_num}")
    except csv.Error as e:
        raise InputError(f"{where}:{reader.line_num}: {e}") from None
    return blocks


def ReadResponses(paths) -> list[Block]:
    """The blocks of the CSV files ``paths`` (a folder: its ``*.csv``)."""
    blocks: dict[tuple, Block] = {}
    for path in _Files(paths):
        text = ReadUserText(
            path, max_bytes=MAX_ANSWERS_BYTES, kind="answers file"
        )
        ParseResponses(text, where=str(path), blocks=blocks)
    return list(blocks.values())


def DecodeResponses(data: bytes, *, where: str) -> dict:
    """``ParseResponses`` of raw bytes (a POST body), UTF-8 required."""
    if len(data) > MAX_ANSWERS_BYTES:
        raise InputError(f"{where}: more than {MAX_ANSWERS_BYTES} bytes")
    text = DecodeUserBytes(data, where=where, kind="answers file")
    return ParseResponses(text, where=where)


def _AddRow(blocks, row, where):
    question = row["question"]
    if question not in QUESTIONS:
        raise InputError(f"{where}: column 'question': unknown {question!r}")
    if question == "meta":
        return
    key = (row["pid"], row["task"])
    block = blocks.setdefault(
        key, Block(row["pid"], row["task"], row["condition"], {}, {}, where)
    )
    if block.condition != row["condition"]:
        raise InputError(
            f"{where}: participant {key[0]!r} task {key[1]!r} has two "
            f"conditions, {block.condition!r} and {row['condition']!r}"
        )
    if question == "video_ended":
        if _Int(row["value"], where, "value", low=0, high=1):
            block.watched.add(row["rated_condition"])
        return
    if question == "attention":
        block.attention[row["item"]] = (
            _Int(row["item_index"], where, "item_index", low=1, high=5),
            _Int(row["value"], where, "value", low=1, high=5),
        )
        return
    if question in _TEXT:
        block.texts[question] = row["value"]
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


def KeywordCode(text: str, keywords) -> bool:
    """The paper's coding: every keyword (or one of its synonyms) occurs
    in ``text`` at a word start, case-insensitively."""
    low = " " + re.sub(r"\s+", " ", text.lower()) + " "
    return all(
        any(re.search(r"(?<![a-z])" + re.escape(s), low) for s in group)
        for group in keywords
    )


def CodeText(block: Block, question: str) -> float:
    """1.0 if the block's open-ended ``question`` is coded correct, 0.0 if
    not, NaN if unanswered."""
    text = block.texts.get(question)
    if text is None:
        return math.nan
    table = GOAL_KEYWORDS if question == "goal_text" else CAUSE_KEYWORDS
    if block.task not in table:
        return math.nan
    return float(KeywordCode(text, table[block.task]))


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
        goal_rating=v.get(("goal_rating", 0), math.nan),
        goal_text=CodeText(block, "goal_text"),
        cause_rank=v.get(("cause_rank", 0), math.nan),
        cause_rating=v.get(("cause_rating", 0), math.nan),
        cause_text=CodeText(block, "cause_text"),
    )


def _Finite(values):
    return [x for x in values if not math.isnan(x)]


def Exclude(blocks: list[Block]) -> tuple[list[Block], dict]:
    """The blocks kept, and how many were left out and why (module doc)."""
    failed = {
        b.pid
        for b in blocks
        if any(want != got for want, got in b.attention.values())
    }
    kept, unwatched = [], 0
    for b in blocks:
        if b.pid in failed:
            continue
        if b.condition not in b.watched:
            unwatched += 1
            continue
        kept.append(b)
    excluded = {
        "participants who failed an attention check": len(failed),
        "blocks whose video was not played to its end": unwatched,
    }
    return kept, excluded


def RankBiserial(x, y) -> float:
    """2U / (n_x n_y) − 1 of the Mann-Whitney U of x against y."""
    u = stats.mannwhitneyu(x, y, alternative="two-sided").statistic
    return 2.0 * float(u) / (len(x) * len(y)) - 1.0


def PairedRankBiserial(d) -> float:
    """Matched-pairs rank-biserial correlation of the differences d:
    (W+ − W−) / (W+ + W−) over the non-zero differences."""
    d = np.asarray([x for x in d if x != 0], dtype=float)
    if d.size == 0:
        return 0.0
    r = stats.rankdata(np.abs(d))
    return float((r[d > 0].sum() - r[d < 0].sum()) / r.sum())


def _BootEffect(fn, groups, *, seed, n_resamples, paired=False):
    """95 % percentile interval of ``fn(*groups)`` over resamples."""
    rng = np.random.default_rng(seed)
    values = []
    for _ in range(n_resamples):
        if paired:
            g = np.asarray(groups[0])
            values.append(fn(g[rng.integers(0, len(g), len(g))]))
        else:
            resampled = [
                np.asarray(g)[rng.integers(0, len(g), len(g))] for g in groups
            ]
            try:
                values.append(fn(*resampled))
            except ValueError:
                continue
    values = [v for v in values if np.isfinite(v)]
    if not values:
        return math.nan, math.nan
    low, high = np.percentile(values, [2.5, 97.5])
    return float(low), float(high)


def _PartialEtaSquared(f, df1, df2):
    return f * df1 / (f * df1 + df2)


def _Rss(y, columns) -> float:
    """Residual sum of squares of the least-squares fit of y on columns."""
    x = np.column_stack([np.ones(len(y))] + columns)
    beta, *_ = np.linalg.lstsq(x, y, rcond=None)
    r = y - x @ beta
    return float(r @ r)


def _Dummies(labels) -> list:
    levels = sorted(set(labels))
    return [np.array([v == lv for v in labels], float) for lv in levels[1:]]


def _EtaSquared(condition, task, y) -> float:
    """Partial η² of condition (type II, with task when it varies), by
    least squares: the bootstrap's fast twin of ``BetweenAnova``."""
    tasks = _Dummies(task)
    full = _Rss(y, _Dummies(condition) + tasks)
    without = _Rss(y, tasks)
    effect = without - full
    return effect / (effect + full) if effect + full > 0 else math.nan


def BetweenAnova(rows, a, b, measure, *, seed, n_resamples):
    """The paper's ANOVA of ``measure`` between conditions a and b:
    ``value ~ C(condition) [+ C(task)]`` (statsmodels, type II), partial
    η² with a bootstrap interval (resampling blocks)."""
    import pandas as pd
    import statsmodels.formula.api as smf
    from statsmodels.stats.anova import anova_lm

    data = pd.DataFrame(rows, columns=["condition", "task", "value"])
    data = data[data.condition.isin([a, b])]
    if data.condition.nunique() < 2:
        return None
    several = data.task.nunique() > 1
    formula = "value ~ C(condition)" + (" + C(task)" if several else "")
    fit = smf.ols(formula, data=data).fit()
    if fit.ssr <= 1e-12 * max(1.0, float(data.value.var() or 0)):
        return None
    table = anova_lm(fit, typ=2)
    f = float(table.loc["C(condition)", "F"])
    df1 = float(table.loc["C(condition)", "df"])
    df2 = float(table.loc["Residual", "df"])
    c = data.condition.to_numpy()
    t = data.task.to_numpy() if several else np.zeros(len(data))
    y = data.value.to_numpy(dtype=float)
    low, high = _BootEffect(
        lambda i: _EtaSquared(c[i], t[i], y[i]),
        [np.arange(len(y))],
        seed=seed,
        n_resamples=min(n_resamples, 500),
        paired=True,
    )
    return Comparison(
        measure,
        "ANOVA" + (" (+ task)" if several else ""),
        a,
        b,
        f,
        float(table.loc["C(condition)", "PR(>F)"]),
        "partial eta^2",
        _PartialEtaSquared(f, df1, df2),
        low,
        high,
        (int(df1), int(df2)),
    )


def AnalyzeResponses(
    responses,
    *,
    conditions=None,
    seed: int = 0,
    n_resamples: int = 2000,
    second_coder=None,
) -> StudyResults:
    """Reads the response CSVs (files or folders) and computes the module
    doc's estimates and tests. ``conditions`` orders them (the first is
    compared with each other one); default: ``CanonicalOrder``.
    ``second_coder``: a CSV of a second coder's codes of the open-ended
    answers (module doc)."""
    blocks, excluded = Exclude(ReadResponses(responses))
    # One order of the blocks whatever the order of the files and rows.
    blocks.sort(key=lambda b: (b.pid, b.task))
    if not blocks:
        raise InputError(
            "no answers left after the exclusions: "
            + ", ".join(f"{v} {k}" for k, v in excluded.items())
        )
    seen = {b.condition for b in blocks}
    conditions = list(conditions) if conditions else CanonicalOrder(seen)
    measures, anova_rows = _Measures(blocks, conditions)
    estimates = {
        m: {
            c: BootstrapCi(
                _Finite(measures[c][m]), seed=seed, n_resamples=n_resamples
            )
            for c in conditions
        }
        for m in MEASURES
    }
    comparisons = _Comparisons(
        measures, anova_rows, conditions, seed, n_resamples
    )
    perception, pc = _Perception(blocks, conditions, seed, n_resamples)
    need = design.NeededPerCondition()
    warnings = [
        f"condition {c!r} has {estimates['goal_rank'][c].n} answered "
        f"blocks; the paper's effects need {need} per condition for 80 % "
        "power (study make prints the design): treat its tests as a pilot"
        for c in conditions
        if estimates["goal_rank"][c].n < need
    ]
    return StudyResults(
        conditions=conditions,
        tasks=sorted({b.task for b in blocks}),
        estimates=estimates,
        perception=perception,
        comparisons=comparisons + pc,
        num_participants=len({b.pid for b in blocks}),
        num_blocks=len(blocks),
        excluded=excluded,
        warnings=warnings,
        kappa=_Kappa(blocks, second_coder) if second_coder else {},
    )


def _Measures(blocks, conditions):
    """Per condition and measure, every block's value (NaN where a block
    does not answer it), and per measure the (condition, task, value)
    rows of the answered ones for the ANOVA."""
    measures = {c: {m: [] for m in MEASURES} for c in conditions}
    anova_rows = {m: [] for m in MEASURES}
    for b in blocks:
        if b.condition not in measures:
            raise InputError(
                f"{b.where}: condition {b.condition!r} is not one of "
                f"{', '.join(conditions)}"
            )
        for m, x in BlockMeasures(b).items():
            measures[b.condition][m].append(x)
            if not math.isnan(x):
                anova_rows[m].append((b.condition, b.task, x))
    return measures, anova_rows


def _Comparisons(measures, anova_rows, conditions, seed, n_resamples):
    """The first condition against each other one, per measure: Fisher's
    exact test of a share; the ANOVA and the rank test of a score."""
    comparisons = []
    a = conditions[0]
    for b in conditions[1:]:
        for m in MEASURES:
            x, y = _Finite(measures[a][m]), _Finite(measures[b][m])
            if not x or not y:
                continue
            if m in _SHARES:
                comparisons.append(_FisherComparison(m, a, b, x, y))
                continue
            anova = BetweenAnova(
                anova_rows[m], a, b, m, seed=seed, n_resamples=n_resamples
            )
            if anova:
                comparisons.append(anova)
            comparisons.append(_RankComparison(m, a, b, x, y, seed))
    return comparisons


def _FisherComparison(m, a, b, x, y) -> Comparison:
    """Fisher's exact test of the shares x and y (0/1 values)."""
    table = [[sum(x), len(x) - sum(x)], [sum(y), len(y) - sum(y)]]
    r = stats.fisher_exact(table)
    return Comparison(
        m,
        "Fisher exact",
        a,
        b,
        float(r.statistic),
        float(r.pvalue),
        "odds ratio",
        float(r.statistic),
        *_OddsRatioCi(table),
    )


def _RankComparison(m, a, b, x, y, seed) -> Comparison:
    """The Mann-Whitney U test of x against y, with the rank-biserial r
    and its bootstrap interval."""
    r = stats.mannwhitneyu(x, y, alternative="two-sided")
    return Comparison(
        m,
        "Mann-Whitney U",
        a,
        b,
        float(r.statistic),
        float(r.pvalue),
        "rank-biserial r",
        RankBiserial(x, y),
        *_BootEffect(RankBiserial, [x, y], seed=seed, n_resamples=500),
    )


def _OddsRatioCi(table):
    """95 % interval of the odds ratio (Woolf's log method, with 0.5
    added to every cell when one is zero)."""
    (a, b), (c, d) = table
    if min(a, b, c, d) == 0:
        a, b, c, d = a + 0.5, b + 0.5, c + 0.5, d + 0.5
    log_or = math.log(a * d / (b * c))
    se = math.sqrt(1 / a + 1 / b + 1 / c + 1 / d)
    return math.exp(log_or - 1.96 * se), math.exp(log_or + 1.96 * se)


def ReadSecondCoder(path) -> dict:
    """(pid, task, question) -> 0/1 of a second coder's CSV."""
    text = ReadUserText(path, max_bytes=MAX_ANSWERS_BYTES, kind="codes file")
    reader = csv.DictReader(io.StringIO(text, newline=""))
    need = ("pid", "task", "question", "code")
    missing = [c for c in need if c not in (reader.fieldnames or [])]
    if missing:
        raise InputError(f"{path}:1: missing columns {', '.join(missing)}")
    codes = {}
    try:
        for row in reader:
            where = f"{path}:{reader.line_num}"
            if row["question"] not in _TEXT:
                raise InputError(
                    f"{where}: column 'question': expected goal_text or "
                    f"cause_text, got {row['question']!r}"
                )
            key = (row["pid"], row["task"], row["question"])
            codes[key] = _Int(row["code"], where, "code", low=0, high=1)
    except csv.Error as e:
        raise InputError(f"{path}:{reader.line_num}: {e}") from None
    return codes


def CohensKappa(x, y) -> float:
    """Cohen's κ = (p_o − p_e) / (1 − p_e) of two 0/1 codings; NaN when
    p_e = 1 (both coders gave every answer the same code)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if x.size == 0:
        return math.nan
    p_o = float(np.mean(x == y))
    p_e = float(x.mean() * y.mean() + (1 - x.mean()) * (1 - y.mean()))
    return math.nan if p_e >= 1.0 else (p_o - p_e) / (1.0 - p_e)


def _Kappa(blocks, path) -> dict:
    codes = ReadSecondCoder(path)
    by_key = {(b.pid, b.task): b for b in blocks}
    out = {}
    for question in sorted(_TEXT):
        mine, theirs = [], []
        for (pid, task, q), code in codes.items():
            block = by_key.get((pid, task))
            if q != question or block is None:
                continue
            value = CodeText(block, question)
            if not math.isnan(value):
                mine.append(value)
                theirs.append(code)
        if mine:
            out[question] = (CohensKappa(mine, theirs), len(mine))
    return out


def _Perception(blocks, conditions, seed, n_resamples):
    """Estimates, the repeated-measures ANOVA and the Wilcoxon test of the
    perception statements; one mean per participant and robot."""
    import pandas as pd
    from statsmodels.stats.anova import AnovaRM

    estimates, comparisons = {}, []
    pids = sorted({b.pid for b in blocks})
    for i, (item, _) in enumerate(PERCEPTION_ITEMS):
        per = {}
        for b in blocks:
            for c in conditions:
                r = b.perception.get((c, i))
                if r is not None:
                    per.setdefault((b.pid, c), []).append(r)
        means = {k: float(np.mean(v)) for k, v in per.items()}
        estimates[item] = {
            c: BootstrapCi(
                [v for b in blocks if (v := b.perception.get((c, i)))],
                seed=seed,
                n_resamples=n_resamples,
            )
            for c in conditions
        }
        a = conditions[0]
        for b in conditions[1:]:
            both = [p for p in pids if (p, a) in means and (p, b) in means]
            d = [means[p, a] - means[p, b] for p in both]
            if len(both) < 2 or not any(d):
                continue
            data = pd.DataFrame(
                [(p, c, means[p, c]) for p in both for c in (a, b)],
                columns=["pid", "condition", "value"],
            )
            if np.var(d) > 1e-12:
                rm = AnovaRM(data, "value", "pid", within=["condition"]).fit()
                row = rm.anova_table.iloc[0]
                f, df1, df2 = (
                    float(row["F Value"]),
                    float(row["Num DF"]),
                    float(row["Den DF"]),
                )
                eta = _PartialEtaSquared(f, df1, df2)
                comparisons.append(
                    Comparison(
                        f"perception:{item}",
                        "repeated-measures ANOVA",
                        a,
                        b,
                        f,
                        float(row["Pr > F"]),
                        "partial eta^2",
                        eta,
                        math.nan,
                        math.nan,
                        (int(df1), int(df2)),
                    )
                )
            r = stats.wilcoxon(d)
            comparisons.append(
                Comparison(
                    f"perception:{item}",
                    "Wilcoxon signed-rank",
                    a,
                    b,
                    float(r.statistic),
                    float(r.pvalue),
                    "rank-biserial r",
                    PairedRankBiserial(d),
                    *_BootEffect(
                        PairedRankBiserial,
                        [d],
                        seed=seed,
                        n_resamples=500,
                        paired=True,
                    ),
                )
            )
    return estimates, comparisons
