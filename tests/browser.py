"""Headless Chromium for tests: Meshcat recordings opened, seeked and
screenshot with Playwright."""

import os
import shutil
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


class RecordingPage:
    """A Meshcat recording opened in headless Chromium (Playwright), its
    animation paused so that a test can seek it and read frames and the
    overlay's DOM. A context manager::

        with RecordingPage(html) as page:
            page.Seek(4.2)
            image = page.Frame()
            text = page.Caption(0)
    """

    def __init__(self, html: Path, *, size=(1024, 768)):
        self._html = Path(html)
        self._size = size

    def __enter__(self):
        executable = Chromium()
        pytest.importorskip(
            "playwright.sync_api",
            reason="Playwright is needed (pip install playwright)",
        )
        from playwright.sync_api import sync_playwright

        self._playwright = sync_playwright().start()
        self._browser = self._playwright.chromium.launch(
            executable_path=executable, args=["--no-sandbox"]
        )
        w, h = self._size
        self.page = self._browser.new_page(viewport={"width": w, "height": h})
        self.page.goto(self._html.resolve().as_uri())
        self.page.wait_for_function(
            "window.viewer && viewer.animator.actions.length > 0",
            timeout=90_000,
        )
        self.page.evaluate("viewer.animator.pause()")
        return self

    def __exit__(self, *exc):
        self._browser.close()
        self._playwright.stop()

    def Duration(self) -> float:
        return float(self.page.evaluate("viewer.animator.duration"))

    def Seek(self, t: float):
        """Shows the animation at time t (s), paused, once the overlay and
        the scene have been redrawn (three animation frames)."""
        self.page.evaluate(
            f"viewer.animator.pause(); viewer.animator.seek({t})"
        )
        self.page.evaluate(
            "new Promise(done => { let n = 3; const f = () => "
            "--n ? requestAnimationFrame(f) : done(); "
            "requestAnimationFrame(f); })"
        )

    def Time(self) -> float:
        """The overlay's animation time (s) as last drawn."""
        return float(
            self.page.evaluate(
                "document.getElementById('incapability-overlay').dataset.time"
            )
        )

    def Caption(self, i: int = 0) -> str:
        return self.page.evaluate(
            f"document.getElementById('incapability-caption-{i}').textContent"
        )

    def Text(self) -> str:
        """All the overlay's text."""
        return self.page.evaluate(
            "document.getElementById('incapability-overlay').innerText"
        )

    def Project(self, p_W) -> tuple[float, float]:
        """Pixel (u, v) of the world point p_W in the current view."""
        x, y, z = (float(v) for v in p_W)
        return tuple(
            self.page.evaluate(
                "(() => { const c = viewer.camera; "
                f"const p = c.position.clone().set({x}, {y}, {z}); "
                "viewer.scene_tree.object.localToWorld(p); p.project(c); "
                "return [(0.5 + 0.5 * p.x) * innerWidth, "
                "(0.5 - 0.5 * p.y) * innerHeight]; })()"
            )
        )

    def Frame(self, png: Path | None = None) -> np.ndarray:
        """The page as an (H, W, 3) float array in [0, 1] (and, with
        ``png``, saved there)."""
        import io

        import matplotlib.image

        data = self.page.screenshot(path=None if png is None else str(png))
        return matplotlib.image.imread(io.BytesIO(data), format="png")[..., :3]


def Greens(image):
    """Mask of the x_d marker's green, lit (the x_f → x_d arrow's too)."""
    r, g, b = np.moveaxis(image, -1, 0)
    return (g - r > 0.15) & (g - b > 0.3) & (g > 0.4)


def XdPixels(image, uv, radius=20):
    """Green pixels within ``radius`` pixels of (u, v)."""
    h, w = image.shape[:2]
    v, u = np.mgrid[:h, :w]
    near = (u - uv[0]) ** 2 + (v - uv[1]) ** 2 < radius**2
    return (Greens(image) & near).sum()
