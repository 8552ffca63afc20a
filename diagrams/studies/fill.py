"""Fills the real questionnaire page in headless Chromium (Playwright).

The driver plays a participant: it opens ``index.html?pid=…``, reads which
task and condition each screen shows, asks ``answer(task, condition,
rated_conditions)`` for the answers, and enters them as a keyboard user
would: it focuses a control, then types; a Likert item is Space on its
first point then ArrowRight; a ranking is Enter on an entry's "Move up"
button, repeated (focus follows the entry); screens are submitted with
Enter on their button. The downloaded CSV is returned as text.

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


def FillQuestionnaire(
    *,
    browser,
    page_path,
    pid: str,
    answer: Callable[[str, str, list[str]], Answers],
    timeout_ms: float = 30_000,
) -> str:
    """Fills ``page_path`` (an index.html) as participant ``pid``; returns
    the CSV that the page offers for download.

    Args:
        browser: a Playwright browser (``LaunchChromium``).
        page_path: the study's index.html.
        pid: the participant id (put in the URL).
        answer: (task, condition, rated_conditions) -> Answers.
        timeout_ms: per-step timeout.
    """
    url = f"{Path(page_path).resolve().as_uri()}?pid={pid}"
    context = browser.new_context(accept_downloads=True)
    page = context.new_page()
    page.set_default_timeout(timeout_ms)
    try:
        page.goto(url)
        _Submit(page.locator("section.intro"), page)
        while True:
            page.wait_for_selector("section.block, section.end")
            if page.locator("section.end").count():
                break
            section = page.locator("section.block")
            task = section.get_attribute("data-task")
            condition = section.get_attribute("data-condition")
            _LOG.debug("pid %s: %s / %s", pid, task, condition)
            rated = page.evaluate(
                "([pid, task]) => studyAssign(pid).blocks"
                ".find(b => b.task === task).rated_conditions",
                [pid, task],
            )
            a = answer(task, condition, rated)
            for name, text in (
                ("goal_text", a.goal_text),
                ("cause_text", a.cause_text),
            ):
                section.locator(f'[data-name="{name}"] textarea').focus()
                page.keyboard.type(text)
            for name, ratings in (
                ("goal_rating", a.goal_ratings),
                ("cause_rating", a.cause_ratings),
            ):
                for f in section.locator(f'fieldset[data-name="{name}"]').all():
                    _Rate(f, ratings[int(f.get_attribute("data-item"))], page)
            _Rank(
                section.locator('[data-name="goal_rank"]'), a.goal_ranking, page
            )
            _Rank(
                section.locator('[data-name="cause_rank"]'),
                a.cause_ranking,
                page,
            )
            _Submit(section, page)
            section = page.locator("section.perception")
            section.wait_for()
            for f in section.locator('fieldset[data-name="perception"]').all():
                robot = f.get_attribute("data-robot")
                item = int(f.get_attribute("data-item"))
                _Rate(f, a.perception[robot][item], page)
            _Submit(section, page)
            page.wait_for_selector("section.perception", state="detached")
        page.locator("#download").focus()
        with page.expect_download() as info:
            page.keyboard.press("Enter")
        return Path(info.value.path()).read_bytes().decode("utf-8")
    finally:
        context.close()
