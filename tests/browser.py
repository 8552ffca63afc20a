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

    def __init__(self, html: Path, *, size=(1024, 768), autoplay=False):
        self._html = Path(html)
        self._size = size
        # Leave the animation playing (see PlayUntil).
        self._autoplay = autoplay

    def __enter__(self):
        executable = Chromium()
        pytest.importorskip(
            "playwright.sync_api",
            reason="Playwright is needed (pip install playwright)",
        )
        from playwright.sync_api import sync_playwright

        self._playwright = sync_playwright().start()
        self._browser = None
        try:
            self._browser = self._playwright.chromium.launch(
                executable_path=executable, args=["--no-sandbox"]
            )
            w, h = self._size
            self.page = self._browser.new_page(
                viewport={"width": w, "height": h}
            )
            self.page.goto(self._html.resolve().as_uri())
            self.page.wait_for_function(
                "window.viewer && viewer.animator.actions.length > 0",
                timeout=90_000,
            )
            if not self._autoplay:
                self.page.evaluate("viewer.animator.pause()")
        except BaseException:
            # Playwright's loop must be stopped even when the page fails to
            # load, or every later test's sync_playwright() refuses to start.
            self.__exit__()
            raise
        return self

    def __exit__(self, *exc):
        try:
            if self._browser is not None:
                self._browser.close()
        finally:
            self._playwright.stop()

    def PlayUntil(self, t: float, timeout_s: float = 120.0) -> float:
        """Lets the animation play on (no seeking) until the first frame
        drawn at time ≥ t after one before t (in this loop or the next),
        pauses there and returns that frame's time (a
        slow renderer overshoots t by up to one frame's interval, so the
        canvas plays at a quarter of its pixels, then is redrawn in full
        once paused)."""
        self.page.evaluate("viewer.renderer.setPixelRatio(0.5)")
        self.page.evaluate(
            "(() => { const a = viewer.animator; const after = "
            "a.after_render.bind(a); let previous = null; "
            "a.after_render = function () { after(); "
            "const now = Math.max(...a.actions.map(x => x.time)); "
            f"if (a.playing && previous !== null && previous < {t} && "
            f"now >= {t}) a.pause(); previous = now; }}; }})()"
        )
        self.page.wait_for_function(
            "!viewer.animator.playing", timeout=int(1000 * timeout_s)
        )
        self.page.evaluate(
            "viewer.renderer.setPixelRatio(window.devicePixelRatio); "
            "viewer.set_dirty()"
        )
        self.page.evaluate(
            "new Promise(done => { let n = 3; const f = () => "
            "--n ? requestAnimationFrame(f) : done(); "
            "requestAnimationFrame(f); })"
        )
        return float(
            self.page.evaluate(
                "Math.max(...viewer.animator.actions.map(x => x.time))"
            )
        )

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
    """Mask of the x_d marker's lime, lit."""
    r, g, b = np.moveaxis(image, -1, 0)
    return (g - r > 0.15) & (g - b > 0.3) & (g > 0.4)


def XdPixels(image, uv, radius=20):
    """Green pixels within ``radius`` pixels of (u, v)."""
    h, w = image.shape[:2]
    v, u = np.mgrid[:h, :w]
    near = (u - uv[0]) ** 2 + (v - uv[1]) ** 2 < radius**2
    return (Greens(image) & near).sum()


# Installed in a recording's page: after every frame Meshcat renders (the
# animator's after_render, called by a single view and by a split one), one
# sample of what the viewer sees: the animation time of the frame, the
# overlay's time and captions, whether the ghost and the body arrows are
# shown, and the ghost's cyan pixels in each half of the canvas (counted on
# every second pixel of every second row, straight from the drawing buffer).
_PROBE = """
(() => {
  const v = window.viewer, a = v.animator, gl = v.renderer.getContext();
  const samples = window.incapabilitySamples = [];
  const after = a.after_render.bind(a);
  let buffer = null;
  function Shown(path) {
    let node = v.scene_tree;
    for (const part of path) {
      node = node.children[part];
      if (!node) return null;
    }
    let o = node.object;
    for (; o; o = o.parent) if (!o.visible) return false;
    return true;
  }
  a.after_render = function () {
    after();
    const W = gl.drawingBufferWidth, H = gl.drawingBufferHeight;
    if (!buffer || buffer.length !== 4 * W * H) {
      buffer = new Uint8Array(4 * W * H);
    }
    gl.readPixels(0, 0, W, H, gl.RGBA, gl.UNSIGNED_BYTE, buffer);
    const cyan = [0, 0];
    for (let y = 0; y < H; y += 2) {
      for (let x = 0; x < W; x += 2) {
        const i = 4 * (y * W + x);
        const r = buffer[i], g = buffer[i + 1], b = buffer[i + 2];
        if (Math.abs(g - b) < 15 && g - r > 38 && g - r < 153 && b - r > 38) {
          cyan[x < W / 2 ? 0 : 1] += 1;
        }
      }
    }
    const overlay = document.getElementById("incapability-overlay");
    samples.push({
      t: Math.max(...a.actions.map(x => x.time)),
      overlay_t: overlay && overlay.dataset.time !== undefined ?
        parseFloat(overlay.dataset.time) : null,
      captions: Array.from(document.querySelectorAll(
        "[id^=incapability-caption-]")).map(c => c.textContent),
      ghost: [Shown(["drake", "attempt_ghost"]),
              Shown(["drake", "baseline_ghost"])],
      arrows: [Shown(["aids", "attempt", "body_arrows"]),
               Shown(["aids", "baseline", "body_arrows"])],
      cyan: cyan,
      playing: a.playing,
    });
  };
})();
"""


def WatchAutoplay(
    html: Path,
    *,
    loops: int = 2,
    size=(1024, 768),
    pixel_ratio: float = 0.5,
    enough=None,
    max_loops: int = 4,
) -> dict:
    """Opens a recording in headless Chromium and lets it autoplay (no
    seeking, no pausing) for at least ``loops`` full loops after it is
    loaded, sampling every rendered frame (see _PROBE); while
    ``enough(samples)`` is False, for more loops, up to ``max_loops`` (a
    slow software renderer draws a few frames a second). The canvas is
    drawn at ``pixel_ratio`` device pixels per CSS pixel, which changes
    how many pixels it has, not what it shows. Returns {"duration": the
    animation's length, "clips": the distinct clip lengths, "samples":
    [dict]}."""
    import time

    executable = Chromium()
    pytest.importorskip(
        "playwright.sync_api",
        reason="Playwright is needed (pip install playwright)",
    )
    from playwright.sync_api import sync_playwright

    wraps_js = (
        "(() => { const s = window.incapabilitySamples; let n = 0;"
        " for (let i = 1; i < s.length; ++i) if (s[i].t < s[i - 1].t) ++n;"
        " return [n, s.length ? s[s.length - 1].t >= s[0].t : false]; })()"
    )
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(
            executable_path=executable, args=["--no-sandbox"]
        )
        try:
            w, h = size
            page = browser.new_page(viewport={"width": w, "height": h})
            page.goto(Path(html).resolve().as_uri())
            page.wait_for_function(
                "window.viewer && viewer.animator.actions.length > 0 && "
                "viewer.animator.playing",
                timeout=90_000,
            )
            page.evaluate(f"viewer.renderer.setPixelRatio({pixel_ratio})")
            page.evaluate(_PROBE)
            duration = float(page.evaluate("viewer.animator.duration"))
            clips = page.evaluate(
                "Array.from(new Set(viewer.animator.actions.map(a => "
                "a._clip.duration)))"
            )
            deadline = time.monotonic() + duration * (max_loops + 1) + 60
            done = loops
            while time.monotonic() < deadline:
                time.sleep(0.5)
                wraps, past_start = page.evaluate(wraps_js)
                if wraps > done or (wraps == done and past_start):
                    samples = page.evaluate("window.incapabilitySamples")
                    if enough is None or enough(samples) or done >= max_loops:
                        break
                    done += 1
            else:
                raise AssertionError(
                    f"{html}: fewer than {loops} loops of {duration} s "
                    "played in time"
                )
        finally:
            browser.close()
    return {"duration": duration, "clips": clips, "samples": samples}


def CaptionBoxes(html: Path, *, times, sizes) -> dict:
    """{(w, h): [[DOM bounding boxes (x, y, w, h) of each caption box]]} of
    the recording seeked to each of ``times`` at each viewport size."""
    result = {}
    with RecordingPage(html, size=sizes[0]) as page:
        for w, h in sizes:
            page.page.set_viewport_size({"width": w, "height": h})
            boxes = []
            for t in times:
                page.Seek(t)
                boxes.append(
                    page.page.evaluate(
                        "Array.from(document.querySelectorAll("
                        "'[id^=incapability-caption-]')).map(c => { "
                        "const r = c.getBoundingClientRect(); "
                        "return [r.x, r.y, r.width, r.height, "
                        "c.textContent]; })"
                    )
                )
            result[w, h] = boxes
    return result
