"""The study's questionnaire page: the Williams-square order, the page's
self-containment, its questions in a real Chromium, and its CSV."""

import collections
import dataclasses as dc
import http.server
import threading

import numpy as np
import pytest
from study_browser import LaunchOrSkip
from study_videos import CONDITIONS, TASKS, VIDEOS, WriteTinyVideos

import incapability.diagrams.studies.questionnaire as mut
from incapability.diagrams.studies import assignment
from incapability.diagrams.studies.fill import FillQuestionnaire, WatchVideos
from incapability.diagrams.studies.participant import SimulateAnswers
from incapability.models import InputError


@pytest.fixture(scope="module")
def browser():
    with LaunchOrSkip() as b:
        yield b


@pytest.fixture
def page_path(tmp_path):
    WriteTinyVideos(tmp_path)
    # Every task per participant: the tests walk through several blocks.
    return mut.WriteStudy(
        tasks=TASKS, videos=VIDEOS, out_dir=tmp_path, every_task=True
    )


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
    study = mut.MakeStudy(tasks=TASKS, videos=VIDEOS, every_task=True)
    seen = collections.Counter()
    for k in range(4):
        for b in mut.StudyAssignment(study, str(k)).blocks:
            seen[b.task, b.condition] += 1
    assert set(seen.values()) == {2}


def test_one_task_per_participant_fills_every_cell_once():
    """The paper's design: n tasks × C conditions cells, each filled once
    by n·C consecutive ids, whichever id the run starts at."""
    tasks = ["lift", "push", "pull"]
    videos = {(t, c): f"{t}_{c}.mp4" for t in tasks for c in CONDITIONS}
    study = mut.MakeStudy(tasks=tasks, videos=videos)
    assert study.every_task is False
    for start in (0, 5, 1000):
        seen = collections.Counter()
        for k in range(start, start + 6):
            (b,) = mut.StudyAssignment(study, str(k)).blocks
            seen[b.task, b.condition] += 1
            assert b.rated_conditions[0] == b.condition
        assert seen == {(t, c): 1 for t in tasks for c in CONDITIONS}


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
    task = page.locator("section.goal").get_attribute("data-task")
    page.close()
    return task, tuple(items)


def test_order_reproducible_and_differs_between_ids(browser, page_path):
    first = _Order(browser, page_path, "P1")
    assert _Order(browser, page_path, "P1") == first
    others = {_Order(browser, page_path, f"P{k}") for k in range(2, 6)}
    assert others - {first}


@pytest.mark.parametrize("every_task", [True, False])
def test_python_assignment_equals_page(browser, tmp_path, every_task):
    page_path = mut.WriteStudy(
        tasks=["lift", "push", "pull"],
        videos={
            (t, c): f"{t}_{c}.mp4"
            for t in ("lift", "push", "pull")
            for c in CONDITIONS
        },
        out_dir=tmp_path,
        every_task=every_task,
    )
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
    ended: e.dataset ? e.dataset.ended || '' : '', value: e.value || '',
    end: !!document.querySelector('section.end')};
}"""


def test_every_question_answerable_with_the_keyboard_alone(browser, page_path):
    """Only Tab, Space, Enter and letters: Tab through the page, play each
    video with Space on it, type each open answer, answer each Likert
    group with Space, move each ranking's first entry down with Enter,
    submit with Enter, then download with Enter."""
    page = browser.new_page(accept_downloads=True)
    page.goto(f"{page_path.as_uri()}?pid=5")
    page.keyboard.press("Tab")
    page.keyboard.press("Tab")
    page.keyboard.press("Enter")
    unlabelled = page.evaluate(
        "() => [...document.querySelectorAll('input,textarea')]"
        ".filter(e => !e.labels.length).length"
    )
    assert unlabelled == 0
    moved = 0
    for _ in range(3000):
        page.keyboard.press("Tab")
        f = page.evaluate(_FOCUSED)
        if f["end"]:
            break
        if f["tag"] == "VIDEO" and f["ended"] == "0":
            # A person presses Space on a video they can see: once it has
            # loaded (Space on a video still loading started nothing, and
            # the wait below timed out).
            page.wait_for_function(
                "() => document.activeElement.readyState >= 3",
                timeout=60_000,
            )
            page.keyboard.press("Space")
            # A tiny video, but a busy 2-core machine (two test workers and
            # their browsers) once needed over Playwright's default 30 s.
            page.wait_for_function(
                "() => document.activeElement.dataset.ended === '1'",
                timeout=120_000,
            )
        elif f["tag"] == "TEXTAREA" and not f["value"]:
            page.keyboard.type("the cup")
        elif f["type"] == "radio" and not f["answered"]:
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
    # The end page says what to do with the answers (no server here).
    end = page.locator("#end-instructions").text_content()
    assert "download your answers" in end and "send the file" in end
    for _ in range(10):
        if page.evaluate("() => document.activeElement.id") == "download":
            break
        page.keyboard.press("Tab")
    with page.expect_download() as info:
        page.keyboard.press("Enter")
    text = open(info.value.path(), encoding="utf-8").read()
    rows = text.splitlines()
    assert rows[0].split(",") == list(mut.CSV_COLUMNS)
    questions = collections.Counter(r.split(",")[5] for r in rows[1:])
    assert questions["perception"] == len(TASKS) * 2 * 8
    # Both attention checks of each task were answered.
    assert questions["attention"] == len(TASKS) * 2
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
    WriteTinyVideos(tmp_path)
    try:
        page_path = mut.WriteStudy(
            tasks=TASKS,
            videos=VIDEOS,
            out_dir=tmp_path,
            every_task=True,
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


def _Start(browser, page_path, pid, query=""):
    page = browser.new_page()
    page.goto(f"{page_path.as_uri()}?pid={pid}{query}")
    page.locator("section.intro button.next").click()
    page.locator("section.goal").wait_for()
    return page


def _Error(page):
    return page.locator("section .error").text_content()


def test_intro_counts_every_video(browser, page_path):
    page = browser.new_page()
    page.goto(page_path.as_uri())
    text = page.locator("#intro-count").text_content()
    # Per task the video of the condition seen, then the other robot's.
    assert text.startswith("You will watch 4 short videos of a robot (2 ")
    # One task per participant (the paper's design): its two robots.
    one = mut.WriteStudy(
        tasks=TASKS, videos=VIDEOS, out_dir=page_path.parent / "one"
    )
    page.goto(one.as_uri())
    text = page.locator("#intro-count").text_content()
    assert text.startswith("You will watch 2 short videos of a robot (1 task)")
    page.close()


def test_cause_block_absent_until_the_goal_block_is_answered(
    browser, page_path
):
    study = mut.LoadStudy(page_path.parent)
    page = _Start(browser, page_path, "2")
    causes = [c for q in study.questions.values() for c in q["causes"]]

    def CausesInPage():
        # The page's elements (the study's JSON is data in a script, not
        # shown): no cause control and no cause statement.
        html = page.locator("#app").inner_html()
        shown = page.evaluate("document.body.innerText")
        controls = page.locator('[data-name^="cause"], section.cause')
        return [c for c in causes if c in html or c in shown] + (
            ["a cause control"] if controls.count() else []
        )

    assert CausesInPage() == []
    page.locator("section.goal button.next").click()
    assert page.locator("section.goal").count() == 1
    assert CausesInPage() == []
    page.close()


def test_questions_disabled_until_the_video_has_ended(browser, page_path):
    page = _Start(browser, page_path, "4")
    section = page.locator("section.goal")
    inputs = section.locator("fieldset.questions input, textarea, .keep")
    n = inputs.count()
    assert n > 10
    assert all(inputs.nth(i).is_disabled() for i in range(n))
    page.locator("section.goal button.next").click()
    assert "watch the video" in _Error(page)
    WatchVideos(section)
    assert not any(inputs.nth(i).is_disabled() for i in range(n))
    page.close()


def _AnswerAllButTheRanking(page, section, kind):
    WatchVideos(section)
    section.locator("textarea").fill("something")
    for f in section.locator("fieldset.likert").all():
        f.locator('input[value="3"]').check()


def test_untouched_ranking_is_refused(browser, page_path):
    page = _Start(browser, page_path, "6")
    section = page.locator("section.goal")
    _AnswerAllButTheRanking(page, section, "goal")
    section.locator("button.next").click()
    assert "in order" in _Error(page)
    assert page.locator("section.goal").count() == 1
    # Keeping the order shown is an answer, and it is what the CSV holds.
    shown = section.locator('[data-name="goal_rank"] li').evaluate_all(
        "els => els.map(e => Number(e.dataset.item))"
    )
    section.locator("button.keep").click()
    section.locator("button.next").click()
    page.locator("section.cause").wait_for()
    rows = page.evaluate("studyCsv()").splitlines()
    ranks = [r.split(",") for r in rows if ",goal_rank," in r]
    ranked = sorted(ranks, key=lambda r: int(r[9]))
    assert [int(r[6]) for r in ranked] == shown
    page.close()


def test_a_reload_keeps_the_answers(browser, page_path):
    page = _Start(browser, page_path, "8")
    section = page.locator("section.goal")
    WatchVideos(section)
    section.locator("textarea").fill("it wanted the cup")
    first = section.locator("fieldset.likert").first
    first.locator('input[value="4"]').check()
    item = first.get_attribute("data-item")
    page.reload()
    section = page.locator("section.goal")
    section.wait_for()
    # The draft is back and the video need not be watched again.
    assert section.locator("textarea").input_value() == "it wanted the cup"
    again = section.locator(f'fieldset.likert[data-item="{item}"]')
    assert again.locator('input[value="4"]').is_checked()
    assert not section.locator("fieldset.questions").evaluate("g => g.disabled")
    _AnswerAllButTheRanking(page, section, "goal")
    section.locator("button.keep").click()
    section.locator("button.next").click()
    page.locator("section.cause").wait_for()
    before = page.evaluate("studyCsv()")
    # A reload stays on the cause screen (no way back) with every answer.
    page.goto(page_path.as_uri())
    page.locator("section.cause").wait_for()
    assert page.evaluate("studyCsv()") == before
    assert before.count(",goal_rating,") == 4
    page.close()


def test_prolific_parameters_are_recorded(browser, page_path):
    page = _Start(
        browser,
        page_path,
        "5f0a",
        "&PROLIFIC_PID=5f0a&STUDY_ID=s123&SESSION_ID=x9",
    )
    rows = page.evaluate("studyCsv()").splitlines()
    meta = {r.split(",")[7]: r.split(",")[9] for r in rows if ",meta," in r}
    assert meta["prolific_pid"] == "5f0a"
    assert meta["study_id"] == "s123"
    assert meta["session_id"] == "x9"
    page.close()
