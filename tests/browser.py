"""Headless Chromium for tests: screenshots of HTML files."""

import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np
import pytest


def Chromium() -> str:
    """The Chromium binary; on CI its absence is a failure, elsewhere the
    test is skipped and says why."""
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    message = (
        "headless Chromium is needed (Debian: apt-get install -y chromium; "
        ".ci/run installs it)"
    )
    if os.environ.get("CI"):
        pytest.fail(message)
    pytest.skip(message)


def Screenshot(html: Path, png: Path, *, virtual_time_ms: int) -> np.ndarray:
    """Renders ``html`` for ``virtual_time_ms`` of virtual time and returns
    the screenshot as an (H, W, 3) float array in [0, 1]."""
    import matplotlib.image

    for attempt in range(2):  # The very first start can hang.
        with tempfile.TemporaryDirectory() as profile:
            try:
                subprocess.run(
                    [
                        Chromium(),
                        "--headless",
                        "--no-sandbox",
                        "--disable-gpu",
                        "--disable-background-networking",
                        "--disable-component-update",
                        "--no-first-run",
                        f"--user-data-dir={profile}",
                        f"--virtual-time-budget={virtual_time_ms}",
                        f"--screenshot={png}",
                        "--window-size=1024,768",
                        html.resolve().as_uri(),
                    ],
                    capture_output=True,
                    timeout=90,
                    check=False,
                )
            except subprocess.TimeoutExpired:
                if attempt == 1:
                    raise
                continue
        if png.exists():
            break
    return matplotlib.image.imread(str(png))[..., :3]
