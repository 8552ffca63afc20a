"""Shared by the study's browser tests: Playwright on Debian's Chromium."""

import pytest
from browser import Chromium


def LaunchOrSkip():
    """A context manager of a headless browser; skips (or fails on CI, as
    ``browser.Chromium`` does) when Chromium or Playwright is missing."""
    executable = Chromium()
    pytest.importorskip(
        "playwright.sync_api",
        reason="Playwright is needed (pip install playwright)",
    )
    from incapability.diagrams.studies.fill import LaunchChromium

    return LaunchChromium(executable_path=executable)
