"""The simulated participant: the observer's goal posterior, the markers it
reads off a video frame (and not off the legend band), the marker scores
of the candidates, and seeded answers that follow the motion."""

import numpy as np
import pytest

import incapability.diagrams.studies.participant as mut
from incapability.diagrams.studies.goal_observer import CANDIDATES

# Lift: the candidates are lift (+z), push (+x), pull (-x), knock over (±y).
UP = np.tile([0.0, 0.0, 0.05], (4, 1))
PUSH = np.tile([0.05, 0.0, 0.0], (4, 1))


def test_goal_posterior_is_a_distribution_peaked_on_the_motion():
    p = mut.GoalPosterior(task="lift", displacements=UP, beta=4.0)
    assert p.shape == (len(CANDIDATES["lift"]),)
    assert p.sum() == pytest.approx(1.0) and (p > 0).all()
    assert np.argmax(p) == 0
    assert (
        np.argmax(mut.GoalPosterior(task="lift", displacements=PUSH, beta=4.0))
        == 1
    )
    # Marker scores add to the motion's: enough of them move the peak.
    shifted = mut.GoalPosterior(
        task="lift", displacements=UP, beta=4.0, marker_scores=[0, 0, 5, 0]
    )
    assert np.argmax(shifted) == 2
    # A larger β is more certain.
    sharp = mut.GoalPosterior(task="lift", displacements=UP, beta=40.0)
    assert sharp[0] > p[0]


def _Frame():
    frame = np.full((40, 60, 3), 200, np.uint8)
    frame[10:13, 5:8] = mut.MARKER_RGB["x_f"]
    frame[10:13, 45:48] = mut.MARKER_RGB["x_d"]
    return frame


def test_markers_are_read_above_the_legend_band_only():
    frame = _Frame()
    assert mut.SceneRows(frame) == 40
    uv_f, uv_d = mut.ReadMarkers([frame])
    np.testing.assert_allclose(uv_f, [6, 11])
    np.testing.assert_allclose(uv_d, [46, 11])
    # A legend band at the bottom, with an x_f-coloured swatch in it.
    legend = frame.copy()
    legend[30:] = mut.LEGEND_RGB
    legend[33:36, 20:23] = mut.MARKER_RGB["x_f"]
    assert mut.SceneRows(legend) == 30
    np.testing.assert_allclose(mut.ReadMarkers([legend])[0], [6, 11])
    # A frame without the x_d disc shows no markers.
    alone = frame.copy()
    alone[10:13, 45:48] = 200
    assert mut.ReadMarkers([alone]) is None


def test_marker_scores_favour_the_direction_seen():
    # A camera looking down -y: world x is picture u, world z is -v.
    def Project(p):
        return np.array([100 * p[0], -100 * p[2]])

    x_f = [0.5, 0.0, 0.8]
    along_x = mut.MarkerScores(
        task="lift",
        markers=([0, 0], [10, 0]),
        project=Project,
        x_f=x_f,
        weight=2,
    )
    assert np.argmax(along_x) == 1 and along_x[1] == pytest.approx(2.0)
    assert along_x[2] == 0.0  # pull, -x, points away from what is seen.
    up = mut.MarkerScores(
        task="lift",
        markers=([0, 0], [0, -10]),
        project=Project,
        x_f=x_f,
        weight=2,
    )
    assert np.argmax(up) == 0
    still = mut.MarkerScores(
        task="lift",
        markers=([3, 3], [3, 3]),
        project=Project,
        x_f=x_f,
        weight=2,
    )
    assert not still.any()


def test_answers_are_seeded_and_follow_the_motion():
    kw = dict(
        task="lift",
        condition="attempt",
        displacements={"attempt": UP, "repeated_failure": PUSH},
        rated_conditions=["attempt", "repeated_failure"],
        options=mut.ParticipantOptions(noise=0.0),
    )
    a = mut.SimulateAnswers(seed=3, **kw)
    assert a == mut.SimulateAnswers(seed=3, **kw)
    assert a.goal_ranking[0] == 0 and sorted(a.goal_ranking) == [0, 1, 2, 3]
    assert all(1 <= r <= 5 for r in a.goal_ratings + a.cause_ratings)
    assert set(a.perception) == {"attempt", "repeated_failure"}
    assert "lift the cup" in a.goal_text
    # Without noise, a robot that showed the goal rates better on it.
    assert a.perception["attempt"][0] > a.perception["repeated_failure"][0]
