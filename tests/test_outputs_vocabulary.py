"""The outputs' vocabulary: phase captions, the legend, and marker colours
told apart from the frame axes and the scenes' objects."""

import numpy as np

import incapability.diagrams.outputs.recording as mut
from incapability.diagrams.outputs import vocabulary
from incapability.models.scenario import LoadScenario


def test_phase_captions_say_what_is_played():
    scenario = LoadScenario("push")
    names = ["approach", "task", "plan", "attempt_1", "rewind_1", "hold"]
    log = {
        "phases": [
            {"name": n, "start": float(i), "end": i + 1.0}
            for i, n in enumerate(names)
        ],
        "baseline": None,
    }
    texts = [
        c.text
        for c in vocabulary.PhaseCaptions(
            log["phases"], scenario, baseline=False
        )
    ]
    assert texts == [
        "reaching for the shelf",
        "trying to push the shelf 0.2 m forward",
        "stuck: the shelf will not move (it is bolted to the floor)",
        "attempt 1 of 1: trying",
        "attempt 1 of 1: rewinding",
        "gives up: the shelf will not move (it is bolted to the floor)",
    ]
    texts = [
        c.text
        for c in vocabulary.PhaseCaptions(
            log["phases"], scenario, baseline=True
        )
    ]
    assert texts[3:5] == [
        "repeat 1 of 1: tries again",
        "repeat 1 of 1: backs off",
    ]


def test_legend_has_an_entry_per_marker_and_arrow_colour():
    entries = vocabulary.Legend()
    colours = [e.rgb for e in entries]
    assert len(set(colours)) == len(colours)
    for b in vocabulary.BODY_POINTS:
        (entry,) = [e for e in entries if e.rgb == vocabulary.Rgb(b)]
        assert b in entry.text
    assert [e.marker for e in entries[:2]] == [True, True]
    assert vocabulary.Legend(goal=False, ghost=False, body_arrows=False) == []


def _Distance(a, b):
    return float(np.linalg.norm(np.subtract(a, b)))


def test_marker_colours_differ_from_frame_axes_and_scene_objects():
    """x_f and x_d are neither an axis colour nor a colour of the objects
    they sit on (the scenes' diffuse colours), by at least 0.35 in RGB."""
    import xml.etree.ElementTree as ET
    from pathlib import Path

    scenes = Path(mut.__file__).resolve().parents[2] / "models" / "scenes"
    diffuse = [
        [float(v) for v in e.text.split()[:3]]
        for f in scenes.glob("*.sdf")
        for e in ET.parse(f).iter("diffuse")
    ]
    assert len(diffuse) > 10
    for name in ("x_f", "x_d"):
        rgb = vocabulary.Rgb(name)
        for other in [*vocabulary.AXIS_COLOURS, *diffuse]:
            assert _Distance(rgb, other) > 0.35, (name, other)
    # The ring is dark: a light marker on a light object still has an edge.
    assert max(vocabulary.Rgb("ring")) < 0.2
    assert _Distance(vocabulary.Rgb("x_f"), vocabulary.Rgb("x_d")) > 0.5
