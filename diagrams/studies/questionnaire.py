"""The paper's user study as one static web page (Sec. 7).

``WriteStudy`` writes ``index.html`` (self-contained: the script, style and
study data are inlined; no server, no external URL; it works from
``file://`` and any static host) and ``study.json``, the manifest. Videos
are referenced by relative paths, so the folder is copied as a whole.

The page reads the participant id from ``?pid=…`` (or asks for it); the id
decides the task order, the condition of each task and the order of the
statements (``assignment.py``, mirrored in ``questionnaire.js``). Per task
the participant watches one video and answers the goal and cause questions
(open-ended, a 5-point rating of each statement, a ranking); then rates
each robot (the condition seen and the others) on the perception
statements (``content.py``). Every control is labelled and keyboard
operable: Likert items are radio groups (arrow keys), a ranking is a list
whose entries have "Move up: <statement>" and "Move down: <statement>"
buttons.

At the end the answers download as CSV (a Blob link) and, if the study was
made with ``post_url``, are POSTed there as ``text/plain`` (a simple
request: no CORS preflight). The CSV has one row per answer and the
columns (``CSV_COLUMNS``):

==================  ======================================================
``pid``             participant id
``block``           0-based position of the task in the participant's order
``task``            task name (``lift``, ...)
``condition``       condition of the video the goal and cause answers are
                    about (the between-subjects factor)
``rated_condition`` the robot the row is about: ``condition``, except in
                    the perception part, which rates every condition
``question``        ``goal_rank``, ``cause_rank`` (value: rank, 1 = first),
                    ``goal_rating``, ``cause_rating``, ``perception``
                    (value: 1-5, "Strongly disagree" to "Strongly
                    agree"), ``goal_text``, ``cause_text`` (value: free
                    text), ``video_ended`` (value: 1 if the video was
                    played to its end, else 0)
``item_index``      statement index in ``study.json`` (0 = the correct
                    goal or the true cause; for ``perception`` the index
                    of the statement in ``perception``); empty for
                    ``*_text`` and ``video_ended``
``item``            the statement (for ``perception`` its id)
``shown_position``  1-based position in which the statement was shown
``value``           see ``question``
``t_shown``         ISO 8601 time the screen was shown
``t_answered``      ISO 8601 time the screen was submitted
==================  ======================================================
"""

import dataclasses as dc
import html
import json
from importlib import resources
from pathlib import Path

from incapability.diagrams.outputs.io import WriteAtomically
from incapability.diagrams.studies import assignment
from incapability.diagrams.studies.content import LIKERT_LABELS, Questions
from incapability.models import InputError

CSV_COLUMNS = (
    "pid",
    "block",
    "task",
    "condition",
    "rated_condition",
    "question",
    "item_index",
    "item",
    "shown_position",
    "value",
    "t_shown",
    "t_answered",
)
# The paper's two conditions (Sec. 7): the expressive attempt first.
DEFAULT_CONDITIONS = ("attempt", "repeated_failure")
MANIFEST_VERSION = 1


@dc.dataclass
class Study:
    """The manifest ``study.json``: everything the page shows."""

    title: str
    tasks: list[str]
    conditions: list[str]
    # Per task: goals, causes (correct first) and perception [id, text].
    questions: dict[str, dict]
    # Per task, per condition: the video's path relative to index.html.
    videos: dict[str, dict[str, str]]
    likert_labels: list[str]
    post_url: str | None
    csv_columns: list[str]
    assignment_rule: str
    version: int = MANIFEST_VERSION


def MakeStudy(
    *,
    tasks,
    conditions=DEFAULT_CONDITIONS,
    videos: dict,
    post_url: str | None = None,
    title: str = "How do you read this robot?",
) -> Study:
    """The study's manifest; ``videos`` maps (task, condition) to a path
    relative to the page."""
    tasks, conditions = list(tasks), list(conditions)
    if not tasks or len(set(tasks)) != len(tasks):
        raise InputError(f"study: tasks must be distinct, got {tasks}")
    if not conditions or len(set(conditions)) != len(conditions):
        raise InputError(
            f"study: conditions must be distinct, got {conditions}"
        )
    table = {t: {} for t in tasks}
    for t in tasks:
        for c in conditions:
            if (t, c) not in videos:
                raise InputError(f"study: no video for ({t!r}, {c!r})")
            path = str(videos[(t, c)])
            if "://" in path or path.startswith("/"):
                raise InputError(
                    f"study: video of ({t!r}, {c!r}) must be a relative "
                    f"path, got {path!r}"
                )
            table[t][c] = path
    questions = {}
    for t in tasks:
        q = Questions(task=t)
        questions[t] = dict(
            goals=q.goals,
            causes=q.causes,
            perception=[list(p) for p in q.perception],
        )
    return Study(
        title=title,
        tasks=tasks,
        conditions=conditions,
        questions=questions,
        videos=table,
        likert_labels=list(LIKERT_LABELS),
        post_url=post_url,
        csv_columns=list(CSV_COLUMNS),
        assignment_rule=assignment.__doc__.strip(),
    )


def StudyAssignment(study: Study, pid: str) -> assignment.Assignment:
    """What participant ``pid`` sees in ``study`` (the page's rule)."""
    return assignment.Assign(
        pid=pid,
        tasks=study.tasks,
        conditions=study.conditions,
        num_goals={t: len(q["goals"]) for t, q in study.questions.items()},
        num_causes={t: len(q["causes"]) for t, q in study.questions.items()},
    )


def _Asset(name: str) -> str:
    return resources.files(__package__).joinpath(name).read_text("utf-8")


def PageHtml(study: Study) -> str:
    """The self-contained page of ``study``."""
    data = json.dumps(dc.asdict(study), ensure_ascii=True)
    # Inside <script>, "</" could close the element early.
    data = data.replace("</", "<\\/")
    title = html.escape(study.title)
    return f"""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{title}</title>
<style>
{_Asset("questionnaire.css")}</style>
</head>
<body>
<main id="app" aria-live="off">
<noscript>This questionnaire needs JavaScript.</noscript>
</main>
<p id="status" class="visually-hidden" role="status" aria-live="polite"></p>
<script type="application/json" id="study-config">{data}</script>
<script>
{_Asset("questionnaire.js")}</script>
</body>
</html>
"""


def WriteStudy(
    *,
    tasks,
    conditions=DEFAULT_CONDITIONS,
    videos: dict,
    out_dir,
    post_url: str | None = None,
    title: str = "How do you read this robot?",
) -> Path:
    """Writes ``out_dir/index.html`` and ``out_dir/study.json``
    atomically; returns the page's path. See the module doc."""
    study = MakeStudy(
        tasks=tasks,
        conditions=conditions,
        videos=videos,
        post_url=post_url,
        title=title,
    )
    out_dir = Path(out_dir)
    WriteAtomically(
        out_dir / "study.json", json.dumps(dc.asdict(study), indent=1) + "\n"
    )
    return WriteAtomically(out_dir / "index.html", PageHtml(study))


def LoadStudy(path) -> Study:
    """Reads a ``study.json`` (or the folder holding it)."""
    path = Path(path)
    if path.is_dir():
        path = path / "study.json"
    try:
        raw = json.loads(path.read_text(encoding="utf-8"))
        return Study(**raw)
    except (OSError, ValueError, TypeError) as e:
        raise InputError(f"{path}: not a study manifest: {e}") from None
