"""Fills the real questionnaire page in headless Chromium (Playwright).

The driver plays a participant: it opens ``index.html?pid=…``, reads which
task and condition each screen shows, asks ``answer(task, condition,
rated_conditions)`` for the answers, and enters them as a keyboard user
would: it plays each video to its end (at 16 × speed; the questions open
only then), focuses a control, then types; a Likert item is Space on its
first point then ArrowRight; a ranking is Enter on an entry's "Move up"
button, repeated (focus follows the entry), or "Keep this order" when the
order shown is the answer; screens (goal, cause, perception per task) are
submitted with Enter on their button. The downloaded CSV is returned as
text.

Playwright's own browser download is not needed: Debian's Chromium is
launched (``CHROMIUM``).
"""

import contextlib
import logging
from pathlib import Path
from typing import Callable

from incapability.diagrams.studies.participant import Answers

CHROMIUM = "/usr/bin/chromium"
_LOG = logging.getLogger(__name__)


@contextlib.contextmanager
def LaunchChromium(*, executable_path: str = CHROMIUM):
    """A headless Chromium browser (Playwright), closed on exit."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        browser = p.chromium.launch(
            executable_path=executable_path,
            args=["--no-sandbox", "--autoplay-policy=no-user-gesture-required"],
        )
        try:
            yield browser
        finally:
            browser.close()


def _Rate(locator, value: int, page):
    locator.locator('input[value="1"]').focus()
    page.keyboard.press("Space")
    for _ in range(value - 1):
        page.keyboard.press("ArrowRight")


def _Rank(group, target: list[int], page):
    """Moves the entries of a ranking into ``target`` order (best first)
    with the "Move up" buttons and Enter."""
    for pos, item in enumerate(target):
        items = group.locator("li").evaluate_all(
            "els => els.map(e => Number(e.dataset.item))"
        )
        steps = items.index(item) - pos
        if steps <= 0:
            continue
        group.locator(f'li[data-item="{item}"] button.up').focus()
        for _ in range(steps):
            page.keyboard.press("Enter")


def _Submit(section, page):
    section.locator("button.next").focus()
    page.keyboard.press("Enter")


def WatchVideos(section, *, rate: float = 16.0):
    """Plays every video of ``section`` whose questions are still closed,
    at ``rate`` × speed, and waits until its questions open."""
    for gate in section.locator("fieldset.questions").all():
        if not gate.evaluate("g => g.disabled"):
            continue
        figure = gate.locator("xpath=preceding-sibling::figure[1]")
        figure.locator("video").evaluate(
            "(v, rate) => { v.muted = true; v.playbackRate = rate; v.play(); }",
            rate,
        )
        gate.wait_for(state="attached")
        gate.page.wait_for_function(
            "g => !g.disabled", arg=gate.element_handle()
        )


def _Attention(section, page, attentive: bool):
    for f in section.locator('fieldset[data-name="attention"]').all():
        page_name = f.get_attribute("data-item")
        expected = page.evaluate(
            "name => JSON.parse(document.getElementById('study-config')"
            ".textContent).attention_checks[name][1]",
            page_name,
        )
        _Rate(f, expected if attentive else 1 + expected % 5, page)


def _Recognition(section, page, kind, text, ratings, ranking, attentive):
    WatchVideos(section)
    section.locator(f'[data-name="{kind}_text"] textarea').focus()
    page.keyboard.type(text)
    for f in section.locator(f'fieldset[data-name="{kind}_rating"]').all():
        _Rate(f, ratings[int(f.get_attribute("data-item"))], page)
    _Attention(section, page, attentive)
    group = section.locator(f'fieldset[data-name="{kind}_rank"]')
    _Rank(group, ranking, page)
    if group.get_attribute("data-touched") != "1":
        group.locator("button.keep").focus()
        page.keyboard.press("Enter")
    _Submit(section, page)


def _Goal(section, page, pid, answer) -> Answers:
    """Answers a goal screen with ``answer`` of its task and condition
    (and the conditions the participant rates); returns the answers, which
    the task's cause and perception screens use too."""
    task = section.get_attribute("data-task")
    condition = section.get_attribute("data-condition")
    _LOG.debug("pid %s: %s / %s", pid, task, condition)
    rated = page.evaluate(
        "([pid, task]) => studyAssign(pid).blocks"
        ".find(b => b.task === task).rated_conditions",
        [pid, task],
    )
    a = answer(task, condition, rated)
    _Recognition(
        section,
        page,
        "goal",
        a.goal_text,
        a.goal_ratings,
        a.goal_ranking,
        a.attentive,
    )
    return a


def _Perception(section, page, a: Answers):
    """Rates every robot of a perception screen, after its videos."""
    WatchVideos(section)
    for f in section.locator('fieldset[data-name="perception"]').all():
        robot = f.get_attribute("data-robot")
        item = int(f.get_attribute("data-item"))
        _Rate(f, a.perception[robot][item], page)
    _Attention(section, page, a.attentive)


def _SubmitAndPost(section, page, leaves_to) -> int:
    """Submits the last screen of a served page: the HTTP status of the
    page's POST of the answers (after it went to ``leaves_to``, if
    given)."""
    with page.expect_response(lambda r: r.request.method == "POST") as posted:
        _Submit(section, page)
    if leaves_to:
        page.wait_for_url(leaves_to)
    return posted.value.status


def FillQuestionnaire(
    *,
    browser,
    page_path,
    pid: str,
    answer: Callable[[str, str, list[str]], Answers],
    timeout_ms: float = 30_000,
    url: str | None = None,
    query: str = "",
    setup: Callable | None = None,
    download: bool = True,
    leaves_to: str | None = None,
) -> str | int:
    """Fills ``page_path`` (an index.html) as participant ``pid``; returns
    the CSV that the page offers for download.

    Args:
        browser: a Playwright browser (``LaunchChromium``).
        page_path: the study's index.html.
        pid: the participant id (put in the URL).
        answer: (task, condition, rated_conditions) -> Answers; asked once
            per task, on its goal screen.
        timeout_ms: per-step timeout.
        url: the page's address instead of ``page_path``'s file:// one
            (``study serve``); ``?pid=`` and ``query`` are appended.
        query: more URL parameters ("&PROLIFIC_PID=…").
        setup: called with the Playwright page before it is opened (to
            route requests).
        download: return the downloaded CSV; False (a served page): wait
            for the page's POST of the answers and return its HTTP status
            (then, if ``leaves_to`` is given, for the page to go there).
        leaves_to: the completion URL the page should go to.
    """
    base = url or Path(page_path).resolve().as_uri()
    context = browser.new_context(accept_downloads=True)
    page = context.new_page()
    page.set_default_timeout(timeout_ms)
    if setup:
        setup(page)
    try:
        page.goto(f"{base}?pid={pid}{query}")
        _Submit(page.locator("section.intro"), page)
        a = None
        while True:
            page.wait_for_selector(
                "section.goal, section.cause, section.perception, section.end"
            )
            if page.locator("section.end").count():
                break
            screen = page.evaluate("document.body.dataset.screen")
            section = page.locator(
                "section.goal, section.cause, section.perception"
            )
            kind = section.get_attribute("class")
            if kind == "goal":
                a = _Goal(section, page, pid, answer)
            elif kind == "cause":
                _Recognition(
                    section,
                    page,
                    "cause",
                    a.cause_text,
                    a.cause_ratings,
                    a.cause_ranking,
                    a.attentive,
                )
            else:
                _Perception(section, page, a)
                last = (
                    page.evaluate("pid => studyAssign(pid).blocks.length", pid)
                    == 1 + int(screen) // 3
                )
                if last and not download:
                    return _SubmitAndPost(section, page, leaves_to)
                _Submit(section, page)
            page.wait_for_function(
                "s => document.body.dataset.screen !== s", arg=screen
            )
        page.locator("#download").focus()
        with page.expect_download() as info:
            page.keyboard.press("Enter")
        return Path(info.value.path()).read_bytes().decode("utf-8")
    finally:
        context.close()
