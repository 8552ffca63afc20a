"""Text and styling over a Meshcat recording, synchronised with its clock.

Meshcat has no text primitive, so a recording (``Meshcat.StaticHtml()``)
gets a small self-contained ``<style>``/``<script>`` overlay: a title line,
a legend, and per robot a label and the caption of the phase being played
("attempt 2 of 3: trying"). The script reads the animation's time from the
page's Meshcat viewer (``viewer.animator``: the time of its longest clip
action, which wraps when the recording loops) on every animation frame, so
the captions follow playing, pausing and seeking. It also styles scene nodes in
time windows (the task object made translucent during the attempts, the
aids drawn on top of the scene, the ghost tinted), says when the
recording plays in slow motion, takes keys to pause, seek and slow down,
and for a side-by-side comparison draws the scene in two panes, each with
the same camera relative to its robot. Nothing is loaded from the
network: the file still opens offline.
"""

import dataclasses as dc
import html as html_lib
import json


@dc.dataclass
class Caption:
    """A text shown while start ≤ t < end (animation time, s)."""

    start: float
    end: float
    text: str


@dc.dataclass
class Track:
    """One robot's label and phase captions."""

    # What the robot is, e.g. "expressive attempt"; "" for none.
    label: str = ""
    # The captions of its phases, in time order.
    captions: list[Caption] = dc.field(default_factory=list)
    # A world point (m): the label and caption are drawn just above it;
    # None puts them at the bottom centre of the page.
    anchor: list[float] | None = None
    # Small text (a name beside a point) instead of a headline.
    small: bool = False


@dc.dataclass
class View:
    """One pane of a split view: the scene drawn with the camera (and the
    lights) moved by ``shift`` and the nodes under ``hide`` hidden, so
    that a robot standing at ``shift`` is seen exactly as the first pane
    sees the robot at the origin."""

    # World frame, m.
    shift: list[float] = dc.field(default_factory=lambda: [0.0, 0.0, 0.0])
    # Meshcat paths hidden in this pane.
    hide: list[str] = dc.field(default_factory=list)


@dc.dataclass
class LegendItem:
    """A legend swatch: RGB in [0, 1], its words, ring (marker) or bar."""

    rgb: list[float]
    text: str
    marker: bool = False


@dc.dataclass
class NodeStyle:
    """A change to the Meshcat scene node at ``path`` (and everything under
    it), inside ``windows`` (animation time, s; empty: always)."""

    # A Meshcat path, e.g. "/drake/attempt"; a node named ``name`` is
    # searched for under it when ``name`` is given.
    path: str
    name: str | None = None
    # Multiplies the materials' opacity.
    opacity: float | None = None
    # Replaces the materials' colour, RGB in [0, 1].
    color: list[float] | None = None
    # Drawn over the scene (no depth test), in this order among the
    # others drawn on top (higher: later).
    on_top: bool = False
    render_order: int = 1000
    # Pushed back in depth (WebGL polygon offset, in depth-buffer units),
    # so that it is hidden where it coincides with other surfaces.
    depth_offset: float = 0.0
    windows: list[tuple[float, float]] = dc.field(default_factory=list)


@dc.dataclass
class Overlay:
    """Everything drawn over one recording."""

    title: str = ""
    subtitle: str = ""
    tracks: list[Track] = dc.field(default_factory=list)
    # Swatches at the bottom (LegendItem, or (RGB, text) pairs).
    legend: list = dc.field(default_factory=list)
    styles: list[NodeStyle] = dc.field(default_factory=list)
    # Panes side by side (empty: one view).
    views: list[View] = dc.field(default_factory=list)
    # [(start, end, factor)]: animation time played in slow motion,
    # factor playback seconds per second of the run.
    slow: list[tuple[float, float, float]] = dc.field(default_factory=list)
    # Say how to pause, seek and slow down, and take the keys for it.
    controls: bool = False


_STYLE = """
#incapability-overlay { position: fixed; inset: 0; pointer-events: none;
  font: 16px/1.3 sans-serif; color: #fff; z-index: 10; }
#incapability-overlay .title { position: absolute; left: 12px; top: 10px;
  right: 260px; background: rgba(0,0,0,.72); padding: 6px 10px;
  border-radius: 4px; }
#incapability-overlay .title b { font-size: 18px; }
#incapability-overlay .help { font-size: 12px; opacity: .85;
  margin-top: 2px; }
#incapability-overlay .bottom { position: absolute; left: 12px;
  right: 12px; bottom: 8px; display: flex; flex-direction: column;
  align-items: center; gap: 6px; }
#incapability-overlay .captions { display: flex; width: 100%;
  justify-content: space-around; gap: 12px; }
#incapability-overlay .captions .track { flex: 0 1 auto; max-width: 100%;
  text-align: center; }
#incapability-overlay .captions.split .track { flex: 1 1 0; min-width: 0; }
#incapability-overlay .slow { background: rgba(120,60,0,.85);
  padding: 1px 8px; border-radius: 4px; font-size: 14px; }
#incapability-overlay .slow:empty { display: none; }
#incapability-overlay .legend { background: rgba(0,0,0,.6);
  padding: 3px 8px; border-radius: 4px; font-size: 13px;
  text-align: center; max-width: 100%; }
#incapability-overlay .legend .item { display: inline-block;
  white-space: nowrap; margin: 0 6px; }
#incapability-overlay .legend .swatch { display: inline-block;
  width: 18px; height: 6px; margin-right: 4px; border-radius: 2px;
  vertical-align: 3px; }
#incapability-overlay .legend .swatch.marker { width: 9px; height: 9px;
  border-radius: 6px; border: 2px solid #15151a;
  box-shadow: 0 0 0 1px #ddd; vertical-align: -1px; }
#incapability-overlay .track.anchored { position: absolute; transform:
  translate(-50%, -100%); text-align: center; white-space: nowrap; }
#incapability-overlay .label { display: inline-block;
  background: rgba(20,20,80,.8); padding: 2px 8px; border-radius: 4px;
  font-weight: bold; }
#incapability-overlay .caption { display: block; margin-top: 4px;
  background: rgba(0,0,0,.78); padding: 4px 12px; border-radius: 4px;
  font-size: 22px; font-weight: bold; overflow-wrap: anywhere; }
#incapability-overlay .caption:empty { display: none; }
#incapability-overlay .small .caption, #incapability-overlay .small .label {
  font-size: 13px; font-weight: normal; padding: 1px 5px; }
#incapability-overlay .divider { position: absolute; top: 0; bottom: 0;
  left: 50%; border-left: 2px solid rgba(0,0,0,.35); }
"""

_HELP = (
    "Keys: space pauses and plays, \u2190 \u2192 seek 1 s, \u2212 and + "
    "slow down and speed up (also: Open Controls \u25b8 Animations \u25b8 "
    "default: pause, time, timeScale)."
)

_SCRIPT = """
(function () {
  const data = JSON.parse(
    document.getElementById("incapability-overlay-data").textContent);
  const root = document.getElementById("incapability-overlay");
  const title = root.querySelector(".title");
  const slow = document.getElementById("incapability-slow");
  const speed = document.getElementById("incapability-speed");
  const tracks = data.tracks.map((track, i) => ({
    track: track,
    box: document.getElementById("incapability-track-" + i),
    caption: document.getElementById("incapability-caption-" + i),
  }));
  // The animation's time: that of its longest clip (every clip of a
  // recording has the same length), or null before it is loaded.
  function Now() {
    const v = window.viewer;
    if (!v || !v.animator || !v.animator.actions.length) return null;
    let best = v.animator.actions[0];
    for (const a of v.animator.actions) {
      if (a._clip.duration > best._clip.duration) best = a;
    }
    return best.time;
  }
  function Inside(windows, t) {
    if (!windows.length) return true;
    return windows.some(w => w[0] <= t && t < w[1]);
  }
  function Find(node, name) {
    if (!name) return node;
    for (const key in node.children) {
      const child = node.children[key];
      if (key === name) return child;
      const found = Find(child, name);
      if (found) return found;
    }
    return null;
  }
  function NodeAt(path, name) {
    let node = window.viewer.scene_tree;
    for (const part of path.split("/").filter(p => p)) {
      node = node.children[part];
      if (!node) return null;
    }
    return Find(node, name);
  }
  function Node(style) { return NodeAt(style.path, style.name); }
  function Apply(style, object, active) {
    object.traverse(o => {
      if (style.on_top && (o.isMesh || o.isLine)) {
        o.renderOrder = active ? style.render_order : 0;
      }
      const materials = o.material ?
        (Array.isArray(o.material) ? o.material : [o.material]) : [];
      for (const m of materials) {
        const u = m.userData;
        if (u.incapabilityOpacity === undefined) {
          u.incapabilityOpacity = m.opacity;
          u.incapabilityTransparent = m.transparent;
          u.incapabilityColor = m.color ? m.color.clone() : null;
        }
        const alpha = active && style.opacity !== null ? style.opacity : 1;
        m.opacity = u.incapabilityOpacity * alpha;
        // On top: in three.js's transparent pass (drawn after the opaque
        // one), last by renderOrder.
        m.transparent = u.incapabilityTransparent || alpha < 1 ||
          (style.on_top && active);
        m.depthWrite = alpha >= 1;
        if (style.on_top) m.depthTest = !active;
        if (style.depth_offset) {
          m.polygonOffset = active;
          m.polygonOffsetFactor = style.depth_offset;
          m.polygonOffsetUnits = style.depth_offset;
        }
        if (style.color && m.color) {
          if (active) m.color.setRGB(...style.color);
          else if (u.incapabilityColor) m.color.copy(u.incapabilityColor);
        }
        m.needsUpdate = true;
      }
    });
  }
  // Panes side by side: the scene drawn once per pane, the camera and the
  // lights moved to that pane's robot, the other robots hidden.
  let split = false;
  function Split() {
    const v = window.viewer;
    if (split || !data.views.length || !v || !v.renderer) return;
    split = true;
    v.render = function () {
      this.controls.update();
      const r = this.renderer;
      const W = r.domElement.clientWidth, H = r.domElement.clientHeight;
      const n = data.views.length, w = W / n;
      this.camera.aspect = w / H;
      this.camera.updateProjectionMatrix();
      this.render_callback();
      r.setScissorTest(true);
      data.views.forEach((view, i) => {
        const hidden = view.hide.map(p => NodeAt(p)).filter(x => x)
          .map(x => [x.object, x.object.visible]);
        for (const [o] of hidden) o.visible = false;
        const moved = ["Cameras", "Lights"]
          .map(k => this.scene_tree.children[k]).filter(x => x)
          .map(x => x.object);
        for (const o of moved) {
          o.position.x += view.shift[0];
          o.position.y += view.shift[1];
          o.position.z += view.shift[2];
        }
        r.setViewport(i * w, 0, w, H);
        r.setScissor(i * w, 0, w, H);
        r.render(this.scene, this.camera);
        for (const o of moved) {
          o.position.x -= view.shift[0];
          o.position.y -= view.shift[1];
          o.position.z -= view.shift[2];
        }
        for (const [o, visible] of hidden) o.visible = visible;
      });
      r.setScissorTest(false);
      r.setViewport(0, 0, W, H);
      this.animator.after_render();
      this.needs_render = false;
    };
    v.set_dirty();
  }
  if (data.controls) {
    window.addEventListener("keydown", e => {
      const v = window.viewer;
      if (!v || !v.animator) return;
      const a = v.animator;
      if (e.key === " ") {
        if (a.playing) a.pause(); else a.play();
      } else if (e.key === "ArrowLeft" || e.key === "ArrowRight") {
        const t = Now() + (e.key === "ArrowLeft" ? -1 : 1);
        a.seek(Math.max(0, Math.min(a.duration, t)));
      } else if (e.key === "-" || e.key === "+" || e.key === "=") {
        const f = e.key === "-" ? 0.5 : 2;
        a.mixer.timeScale = Math.max(0.125, Math.min(2,
          a.mixer.timeScale * f));
      } else {
        return;
      }
      e.preventDefault();
      v.set_dirty();
    });
  }
  const state = data.styles.map(() => ({object: null, active: null}));
  function Tick() {
    const t = Now();
    if (t !== null) {
      Split();
      root.dataset.time = t.toFixed(3);
      data.styles.forEach((style, i) => {
        const node = Node(style);
        if (!node) return;
        const active = Inside(style.windows, t);
        // Re-applied when Meshcat replaced the object (a late load).
        if (state[i].object !== node.object || state[i].active !== active) {
          Apply(style, node.object, active);
          state[i] = {object: node.object, active: active};
          window.viewer.set_dirty();
        }
      });
      if (slow) {
        const w = data.slow.find(w => w[0] <= t && t < w[1]);
        const text = w ? "slow motion: 1/" + w[2].toFixed(1) +
          " of the run's speed" : "";
        if (slow.textContent !== text) slow.textContent = text;
      }
      if (speed) {
        const s = window.viewer.animator.mixer.timeScale;
        const text = s === 1 ? "" : "playing at " + s + "\u00d7";
        if (speed.textContent !== text) speed.textContent = text;
      }
      for (const x of tracks) {
        const c = x.track.captions.find(c => c.start <= t && t < c.end);
        const text = c ? c.text : "";
        if (x.caption.textContent !== text) x.caption.textContent = text;
        if (x.track.anchor && window.viewer.camera) {
          const p = window.viewer.camera.position.clone().set(
            ...x.track.anchor);
          window.viewer.scene_tree.object.localToWorld(p);
          p.project(window.viewer.camera);
          // Below the title, whatever the camera.
          const below = (title ? title.offsetTop + title.offsetHeight : 0) +
            x.box.offsetHeight + 8;
          const y = root.clientHeight * (0.5 - 0.5 * p.y);
          x.box.style.left = (50 + 50 * p.x) + "%";
          x.box.style.top = Math.max(below, y) + "px";
        }
      }
    }
    window.requestAnimationFrame(Tick);
  }
  window.requestAnimationFrame(Tick);
})();
"""


def _Rgb(rgb) -> str:
    r, g, b = (round(255 * float(v)) for v in rgb)
    return f"rgb({r},{g},{b})"


def _Json(overlay: Overlay) -> str:
    """The overlay's data as JSON that is safe inside a <script>."""
    text = json.dumps(dc.asdict(overlay), ensure_ascii=True)
    return text.replace("</", "<\\/")


def _LegendItems(legend) -> list[LegendItem]:
    items = []
    for item in legend:
        if isinstance(item, (tuple, list)):
            item = LegendItem(list(item[0]), item[1])
        elif not isinstance(item, LegendItem):
            item = LegendItem(list(item.rgb), item.text, item.marker)
        items.append(item)
    return items


def InjectOverlay(html: str, overlay: Overlay) -> str:
    """``html`` (a Meshcat static HTML page) with ``overlay`` added before
    its last ``</body>``: the title (and how to pause, seek and slow down),
    one box per track (ids ``incapability-track-i`` with a
    ``incapability-caption-i``; a track without an anchor sits at the
    bottom, side by side with the other such tracks), the slow-motion
    notice, the legend, the overlay's data as JSON, and the script that
    keeps them in time with the animation. Raises ValueError if the page
    has no ``</body>``."""
    at = html.rfind("</body>")
    if at < 0:
        raise ValueError("not an HTML page: no </body>")
    e = html_lib.escape
    overlay = dc.replace(overlay, legend=_LegendItems(overlay.legend))
    parts = ['<div id="incapability-overlay">']
    if len(overlay.views) > 1:
        parts.append('<div class="divider"></div>')
    if overlay.title or overlay.subtitle or overlay.controls:
        parts.append(
            '<div class="title">'
            + (f"<b>{e(overlay.title)}</b>" if overlay.title else "")
            + (f"<br>{e(overlay.subtitle)}" if overlay.subtitle else "")
            + (
                f'<div class="help">{e(_HELP)} '
                '<span id="incapability-speed"></span></div>'
                if overlay.controls
                else ""
            )
            + "</div>"
        )
    bottom = []
    for i, track in enumerate(overlay.tracks):
        kind = " anchored" if track.anchor else ""
        kind += " small" if track.small else ""
        label = (
            f'<span class="label">{e(track.label)}</span>'
            if track.label
            else ""
        )
        box = (
            f'<div class="track{kind}" id="incapability-track-{i}">'
            f'{label}<span class="caption" id="incapability-caption-{i}">'
            "</span></div>"
        )
        (parts if track.anchor else bottom).append(box)
    parts.append('<div class="bottom">')
    if overlay.slow:
        parts.append('<div class="slow" id="incapability-slow"></div>')
    if bottom:
        split = " split" if len(bottom) > 1 else ""
        parts.append(f'<div class="captions{split}">{"".join(bottom)}</div>')
    if overlay.legend:
        items = "".join(
            '<span class="item"><span class="swatch'
            + (" marker" if item.marker else "")
            + f'" style="background:{_Rgb(item.rgb)}"></span>'
            f"{e(item.text)}</span>"
            for item in overlay.legend
        )
        parts.append(f'<div class="legend">{items}</div>')
    parts.append("</div></div>")
    injected = (
        f"<style>{_STYLE}</style>\n"
        + "".join(parts)
        + '\n<script type="application/json" '
        f'id="incapability-overlay-data">{_Json(overlay)}</script>\n'
        f"<script>{_SCRIPT}</script>\n"
    )
    return html[:at] + injected + html[at:]
