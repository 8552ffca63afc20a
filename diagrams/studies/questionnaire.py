"""The paper's user study as one static web page (Sec. 7).

``WriteStudy`` writes ``index.html`` (self-contained: the script, style and
study data are inlined; no server, no external URL; it works from
``file://`` and any static host) and ``study.json``, the manifest. Videos
are referenced by relative paths, so the folder is copied as a whole.

The page reads the participant id from ``?pid=…`` or Prolific's
``?PROLIFIC_PID=…`` (or asks for it); Prolific's ``PROLIFIC_PID``,
``STUDY_ID`` and ``SESSION_ID`` are recorded as ``meta`` rows. The id
decides the task (or, with ``every_task``, the order of all tasks), the
condition of each task and the order of the statements (``assignment.py``,
mirrored in ``questionnaire.js``). Per task, as in the paper's Sec. 7,
three screens follow one another with no way back: the goal block
(open-ended, a 5-point rating of each goal statement, a ranking) about one
video, then the cause block about the same video,
then the perception block rating each robot (the condition seen and the
others, each with its video). A screen's questions are disabled until its
video has played to its end; a ranking is accepted only once an entry was
moved or "Keep this order" pressed; the cause and perception screens each
hold one instructed-response item (``content.ATTENTION_CHECKS``). Answers
and drafts are kept in ``localStorage`` (key: the study's ``study_id`` and
the participant id) so a reload resumes on the same screen; they are
removed once the server has received them. Every control is labelled and
keyboard operable: Likert items are radio groups (arrow keys), a ranking
is a list whose entries have "Move up: <statement>" and "Move down:
<statement>" buttons.

At the end the answers download as CSV (a Blob link) and, if the page has
a ``post_url`` (``study serve`` sets it), are POSTed there as
``text/plain`` (a simple request: no CORS preflight); then the page goes
to ``completion_url`` if one is set (Prolific's completion link). The CSV
has one row per answer and the columns (``CSV_COLUMNS``):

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
                    text), ``video_ended`` (value: 1, the video was
                    played to its end), ``attention`` (item: the page,
                    ``item_index``: the instructed point, value: the
                    point chosen), ``meta`` (item: ``started``,
                    ``prolific_pid``, ``study_id`` or ``session_id``;
                    value: its value)
``item_index``      statement index in ``study.json`` (0 = the correct
                    goal or the true cause; for ``perception`` the index
                    of the statement in ``perception``); empty for
                    ``*_text``, ``video_ended`` and ``meta``
``item``            the statement (for ``perception`` its id)
``shown_position``  1-based position in which the statement was shown
``value``           see ``question``
``t_shown``         ISO 8601 time the screen was shown
``t_answered``      ISO 8601 time the screen was submitted
==================  ======================================================
"""

import dataclasses as dc
import hashlib
import html
import json
from importlib import resources
from pathlib import Path

from incapability.diagrams.outputs.io import WriteAtomically
from incapability.diagrams.studies import assignment
from incapability.diagrams.studies.content import (
    ATTENTION_CHECKS,
    LIKERT_LABELS,
    Questions,
)
from incapability.models import InputError
from incapability.models.user_files import ReadUserText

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
MANIFEST_VERSION = 2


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
    # Whether each participant sees every task (True) or one (False: the
    # paper's design, task between-subjects); see assignment.py.
    every_task: bool = False
    # Whether the videos carry the aids (x_f/x_d markers, phase captions):
    # False for the paper's stimuli, True for a pilot (``--aids``).
    aids: bool = False
    # Page -> [instructed-response statement, the point 1-5 it asks for].
    attention_checks: dict = dc.field(
        default_factory=lambda: {
            k: list(v) for k, v in ATTENTION_CHECKS.items()
        }
    )
    # Where the end page sends the participant after a successful POST.
    completion_url: str | None = None
    # What the end page tells the participant (None: the default text).
    end_instructions: str | None = None
    # A hash of what the participant is asked (keys the stored answers).
    study_id: str = ""
    version: int = MANIFEST_VERSION


def MakeStudy(
    *,
    tasks,
    conditions=DEFAULT_CONDITIONS,
    videos: dict,
    post_url: str | None = None,
    title: str = "How do you read this robot?",
    aids: bool = False,
    every_task: bool = False,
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
    study = Study(
        title=title,
        tasks=tasks,
        conditions=conditions,
        questions=questions,
        videos=table,
        likert_labels=list(LIKERT_LABELS),
        post_url=post_url,
        csv_columns=list(CSV_COLUMNS),
        assignment_rule=assignment.__doc__.strip(),
        aids=bool(aids),
        every_task=bool(every_task),
    )
    return dc.replace(study, study_id=StudyId(study))


def StudyId(study: Study) -> str:
    """16 hex digits of SHA-256 over what the participant is asked and
    shown (not the URLs): a changed study does not resume old drafts."""
    asked = dict(
        title=study.title,
        tasks=study.tasks,
        conditions=study.conditions,
        questions=study.questions,
        videos=study.videos,
        attention_checks=study.attention_checks,
        every_task=study.every_task,
        version=study.version,
    )
    text = json.dumps(asked, sort_keys=True, ensure_ascii=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def StudyAssignment(study: Study, pid: str) -> assignment.Assignment:
    """What participant ``pid`` sees in ``study`` (the page's rule)."""
    return assignment.Assign(
        pid=pid,
        tasks=study.tasks,
        conditions=study.conditions,
        num_goals={t: len(q["goals"]) for t, q in study.questions.items()},
        num_causes={t: len(q["causes"]) for t, q in study.questions.items()},
        every_task=study.every_task,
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
    aids: bool = False,
    every_task: bool = False,
) -> Path:
    """Writes ``out_dir/index.html`` and ``out_dir/study.json``
    atomically; returns the page's path. See the module doc."""
    study = MakeStudy(
        tasks=tasks,
        conditions=conditions,
        videos=videos,
        post_url=post_url,
        title=title,
        aids=aids,
        every_task=every_task,
    )
    out_dir = Path(out_dir)
    WriteAtomically(
        out_dir / "study.json", json.dumps(dc.asdict(study), indent=1) + "\n"
    )
    return WriteAtomically(out_dir / "index.html", PageHtml(study))


# The largest study.json read, bytes.
MAX_MANIFEST_BYTES = 4 << 20


def LoadStudy(path) -> Study:
    """Reads a ``study.json`` (or the folder holding it)."""
    path = Path(path)
    if path.is_dir():
        path = path / "study.json"
    text = ReadUserText(path, max_bytes=MAX_MANIFEST_BYTES, kind="study.json")
    try:
        raw = json.loads(text)
        if raw.get("version") != MANIFEST_VERSION:
            raise ValueError(
                f"version {raw.get('version')!r}, expected "
                f"{MANIFEST_VERSION} (make the study again)"
            )
        return Study(**raw)
    except (ValueError, TypeError, AttributeError) as e:
        raise InputError(f"{path}: not a study manifest: {e}") from None
