"""Text and styling over a Meshcat recording, synchronised with its clock.

Meshcat has no text primitive, so a recording (``Meshcat.StaticHtml()``)
gets a small self-contained ``<style>``/``<script>`` overlay: a title line,
a legend, and per robot a label and the caption of the phase being played
("attempt 2 of 3"). The script reads the animation's time from the page's
Meshcat viewer (``viewer.animator``: the time of its longest clip action,
which wraps when the recording loops) on every animation frame, so the
captions follow playing, pausing and seeking. It also styles scene nodes in
time windows (the task object made translucent during the attempts, the
aids drawn on top of the scene, the ghost tinted). Nothing is loaded from
the network: the file still opens offline.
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
    # Drawn over the scene (no depth test).
    on_top: bool = False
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
    # (RGB in [0, 1], text) swatches in the corner.
    legend: list[tuple[list[float], str]] = dc.field(default_factory=list)
    styles: list[NodeStyle] = dc.field(default_factory=list)


_STYLE = """
#incapability-overlay { position: fixed; inset: 0; pointer-events: none;
  font: 16px/1.3 sans-serif; color: #fff; z-index: 10; }
#incapability-overlay .title { position: absolute; left: 12px; top: 10px;
  right: 260px; background: rgba(0,0,0,.72); padding: 6px 10px;
  border-radius: 4px; }
#incapability-overlay .title b { font-size: 18px; }
#incapability-overlay .legend { position: absolute; left: 12px;
  bottom: 10px; background: rgba(0,0,0,.6); padding: 4px 8px;
  border-radius: 4px; font-size: 13px; }
#incapability-overlay .legend span.swatch { display: inline-block;
  width: 11px; height: 11px; margin: 0 5px 0 10px; border-radius: 6px;
  vertical-align: -1px; }
#incapability-overlay .track { position: absolute; transform:
  translate(-50%, -100%); text-align: center; white-space: nowrap; }
#incapability-overlay .track.fixed { left: 50%; bottom: 48px;
  transform: translate(-50%, 0); }
#incapability-overlay .label { display: inline-block;
  background: rgba(20,20,80,.8); padding: 2px 8px; border-radius: 4px;
  font-weight: bold; }
#incapability-overlay .caption { display: block; margin-top: 4px;
  background: rgba(0,0,0,.78); padding: 4px 12px; border-radius: 4px;
  font-size: 22px; font-weight: bold; }
#incapability-overlay .caption:empty { display: none; }
#incapability-overlay .small .caption, #incapability-overlay .small .label {
  font-size: 13px; font-weight: normal; padding: 1px 5px; }
"""

_SCRIPT = """
(function () {
  const data = JSON.parse(
    document.getElementById("incapability-overlay-data").textContent);
  const root = document.getElementById("incapability-overlay");
  const title = root.querySelector(".title");
  const tracks = data.tracks.map((track, i) => ({
    track: track,
    box: document.getElementById("incapability-track-" + i),
    caption: document.getElementById("incapability-caption-" + i),
  }));
  // The animation's time: that of its longest clip (each clip loops at its
  // own duration), or null before the recording is loaded.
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
  function Node(style) {
    let node = window.viewer.scene_tree;
    for (const part of style.path.split("/").filter(p => p)) {
      node = node.children[part];
      if (!node) return null;
    }
    return Find(node, style.name);
  }
  function Apply(style, object, active) {
    object.traverse(o => {
      if (style.on_top && (o.isMesh || o.isLine)) {
        o.renderOrder = active ? 1000 : 0;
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
  const state = data.styles.map(() => ({object: null, active: null}));
  function Tick() {
    const t = Now();
    if (t !== null) {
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


def InjectOverlay(html: str, overlay: Overlay) -> str:
    """``html`` (a Meshcat static HTML page) with ``overlay`` added before
    its last ``</body>``: the title, the legend and one box per track
    (ids ``incapability-track-i`` with a ``incapability-caption-i``), the
    overlay's data as JSON, and the script that keeps them in time with the
    animation. Raises ValueError if the page has no ``</body>``."""
    at = html.rfind("</body>")
    if at < 0:
        raise ValueError("not an HTML page: no </body>")
    e = html_lib.escape
    parts = ['<div id="incapability-overlay">']
    if overlay.title or overlay.subtitle:
        parts.append(
            f'<div class="title"><b>{e(overlay.title)}</b>'
            + (f"<br>{e(overlay.subtitle)}" if overlay.subtitle else "")
            + "</div>"
        )
    for i, track in enumerate(overlay.tracks):
        fixed = "" if track.anchor else " fixed"
        fixed += " small" if track.small else ""
        label = (
            f'<span class="label">{e(track.label)}</span>'
            if track.label
            else ""
        )
        parts.append(
            f'<div class="track{fixed}" id="incapability-track-{i}">'
            f'{label}<span class="caption" id="incapability-caption-{i}">'
            "</span></div>"
        )
    if overlay.legend:
        items = "".join(
            f'<span class="swatch" style="background:{_Rgb(rgb)}"></span>'
            f"{e(text)}"
            for rgb, text in overlay.legend
        )
        parts.append(f'<div class="legend">{items}</div>')
    parts.append("</div>")
    injected = (
        f"<style>{_STYLE}</style>\n"
        + "".join(parts)
        + '\n<script type="application/json" '
        f'id="incapability-overlay-data">{_Json(overlay)}</script>\n'
        f"<script>{_SCRIPT}</script>\n"
    )
    return html[:at] + injected + html[at:]
