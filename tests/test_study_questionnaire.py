import collections
import dataclasses as dc
import http.server
import threading

import numpy as np
import pytest
from study_browser import LaunchOrSkip

import incapability.diagrams.studies.questionnaire as mut
from incapability.diagrams.studies import assignment
from incapability.diagrams.studies.fill import FillQuestionnaire
from incapability.diagrams.studies.participant import SimulateAnswers
from incapability.models import InputError

TASKS = ["lift", "push"]
CONDITIONS = list(mut.DEFAULT_CONDITIONS)
VIDEOS = {(t, c): f"videos/{t}_{c}.mp4" for t in TASKS for c in CONDITIONS}


@pytest.fixture(scope="module")
def browser():
    with LaunchOrSkip() as b:
        yield b


@pytest.fixture
def page_path(tmp_path):
    return mut.WriteStudy(tasks=TASKS, videos=VIDEOS, out_dir=tmp_path)


def test_williams_square_is_balanced():
    for n in range(1, 7):
        rows = assignment.WilliamsSquare(n)
        assert len(rows) == (2 * n if n % 2 and n > 1 else n)
        for position in range(n):
            counts = collections.Counter(r[position] for r in rows)
            assert set(counts.values()) == {len(rows) // n}
        follows = collections.Counter(
            (r[i], r[i + 1]) for r in rows for i in range(n - 1)
        )
        assert len(set(follows.values())) <= 1


def test_conditions_are_balanced_over_consecutive_ids():
    study = mut.MakeStudy(tasks=TASKS, videos=VIDEOS)
    seen = collections.Counter()
    for k in range(4):
        for b in mut.StudyAssignment(study, str(k)).blocks:
            seen[b.task, b.condition] += 1
    assert set(seen.values()) == {2}


def test_bad_inputs():
    with pytest.raises(InputError, match="no video"):
        mut.MakeStudy(tasks=TASKS, videos={})
    with pytest.raises(InputError, match="relative"):
        mut.MakeStudy(
            tasks=["lift"],
            conditions=["attempt"],
            videos={("lift", "attempt"): "https://x/y.mp4"},
        )
    with pytest.raises(InputError, match="participant id"):
        assignment.PidNumber("a b")


def test_page_is_self_contained(page_path):
    text = page_path.read_text()
    assert "http://" not in text and "https://" not in text
    assert (page_path.parent / "study.json").exists()
    study = mut.LoadStudy(page_path.parent)
    assert study.questions["lift"]["goals"][0].endswith("lift the cup.")


def _Order(browser, page_path, pid):
    page = browser.new_page()
    page.goto(f"{page_path.as_uri()}?pid={pid}")
    page.keyboard.press("Tab")
    page.keyboard.press("Tab")
    page.keyboard.press("Enter")
    items = page.locator('[data-name="goal_rank"] li').evaluate_all(
        "els => els.map(e => Number(e.dataset.item))"
    )
    task = page.locator("section.block").get_attribute("data-task")
    page.close()
    return task, tuple(items)


def test_order_reproducible_and_differs_between_ids(browser, page_path):
    first = _Order(browser, page_path, "P1")
    assert _Order(browser, page_path, "P1") == first
    others = {_Order(browser, page_path, f"P{k}") for k in range(2, 6)}
    assert others - {first}


def test_python_assignment_equals_page(browser, page_path):
    study = mut.LoadStudy(page_path.parent)
    page = browser.new_page()
    page.goto(page_path.as_uri())
    for pid in ["0", "1", "2", "3", "17", "2147483648", "P7", "abc-x_9"]:
        js = page.evaluate("pid => studyAssign(pid)", pid)
        assert js == dc.asdict(mut.StudyAssignment(study, pid)), pid
    page.close()


_FOCUSED = """() => {
  const e = document.activeElement;
  const f = e.closest('fieldset');
  const li = e.closest('li');
  return {tag: e.tagName, type: e.type || '', cls: e.className || '',
    group: f ? f.dataset.name || '' : '',
    answered: f ? !!f.querySelector('input:checked') : false,
    first: li ? li === li.parentElement.firstElementChild : false,
    end: !!document.querySelector('section.end')};
}"""


def test_every_question_answerable_with_the_keyboard_alone(browser, page_path):
    """Only Tab, Space and Enter: Tab through the page, answer each Likert
    group with Space, move each ranking's first entry down with Enter,
    submit with Enter, then download with Enter."""
    page = browser.new_page(accept_downloads=True)
    page.goto(f"{page_path.as_uri()}?pid=5")
    unlabelled = page.evaluate(
        "() => [...document.querySelectorAll('input,textarea')]"
        ".filter(e => !e.labels.length).length"
    )
    assert unlabelled == 0
    moved = 0
    for _ in range(2000):
        page.keyboard.press("Tab")
        f = page.evaluate(_FOCUSED)
        if f["end"]:
            break
        if f["type"] == "radio" and not f["answered"]:
            page.keyboard.press("Space")
        elif "down" in f["cls"] and f["first"]:
            page.keyboard.press("Enter")
            moved += 1
        elif "next" in f["cls"]:
            labels = page.evaluate(
                "() => [...document.querySelectorAll('section input,"
                "section textarea')].filter(e => !e.labels.length).length"
                " + [...document.querySelectorAll('section button')]"
                ".filter(b => !(b.getAttribute('aria-label')"
                " || b.textContent.trim())).length"
            )
            assert labels == 0
            page.keyboard.press("Enter")
    else:
        pytest.fail("Tab never reached the end of the questionnaire")
    # Two rankings per task, each moved once (more if Tab revisits none).
    assert moved >= 2 * len(TASKS)
    for _ in range(10):
        if page.evaluate("() => document.activeElement.id") == "download":
            break
        page.keyboard.press("Tab")
    with page.expect_download() as info:
        page.keyboard.press("Enter")
    text = open(info.value.path(), encoding="utf-8").read()
    rows = text.splitlines()
    assert rows[0].split(",") == list(mut.CSV_COLUMNS)
    assert sum(",perception," in r for r in rows) == len(TASKS) * 2 * 8
    page.close()


def _Displacements(task):
    up = {"lift": [0, 0, 0.08], "push": [0.08, 0, 0]}[task]
    return {
        "attempt": np.tile(up, (4, 1)),
        "repeated_failure": np.tile([0.01, 0.0, 0.005], (4, 1)),
    }


class _Recorder(http.server.BaseHTTPRequestHandler):
    bodies: list = []

    def do_POST(self):  # noqa: N802 (http.server's name)
        n = int(self.headers["Content-Length"])
        _Recorder.bodies.append(self.rfile.read(n).decode())
        self.send_response(200)
        self.send_header("Access-Control-Allow-Origin", "*")
        self.end_headers()

    def log_message(self, *args):
        pass


def test_csv_has_the_documented_columns_and_is_posted(browser, tmp_path):
    server = http.server.HTTPServer(("127.0.0.1", 0), _Recorder)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    try:
        page_path = mut.WriteStudy(
            tasks=TASKS,
            videos=VIDEOS,
            out_dir=tmp_path,
            post_url=f"http://127.0.0.1:{server.server_port}/answers",
        )
        given = {}

        def Answer(task, condition, rated):
            given[task] = SimulateAnswers(
                task=task,
                condition=condition,
                displacements=_Displacements(task),
                rated_conditions=rated,
                seed=3,
            )
            return given[task]

        text = FillQuestionnaire(
            browser=browser, page_path=page_path, pid="7", answer=Answer
        )
        for _ in range(50):
            if _Recorder.bodies:
                break
            threading.Event().wait(0.1)
    finally:
        server.shutdown()
    assert _Recorder.bodies == [text]
    import csv
    import io

    rows = list(csv.DictReader(io.StringIO(text)))
    assert list(rows[0]) == list(mut.CSV_COLUMNS)
    for task, a in given.items():
        ranks = {
            int(r["item_index"]): int(r["value"])
            for r in rows
            if r["task"] == task and r["question"] == "goal_rank"
        }
        assert [i for i, _ in sorted(ranks.items(), key=lambda x: x[1])] == (
            a.goal_ranking
        )
        ratings = [
            int(r["value"])
            for r in sorted(
                (
                    r
                    for r in rows
                    if r["task"] == task and r["question"] == "cause_rating"
                ),
                key=lambda r: int(r["item_index"]),
            )
        ]
        assert ratings == a.cause_ratings
        text_row = next(
            r
            for r in rows
            if r["task"] == task and r["question"] == "goal_text"
        )
        assert text_row["value"] == a.goal_text
