"""The recording's camera: the --camera views, their parsing and usage
errors, and a framed view that sees every point."""

import argparse

import numpy as np
import pytest

from incapability.diagrams.cli import exits
from incapability.diagrams.cli import main as cli
from incapability.diagrams.outputs.camera import (
    MESHCAT_FOV_Y,
    CameraView,
    FramedCameraPose,
    ParseCameraView,
    RightOf,
    ViewDirection,
)
from incapability.models.scenario import LoadScenario


def test_camera_views_parse_and_bad_ones_are_usage_errors():
    assert ParseCameraView("side") == CameraView(name="side")
    view = ParseCameraView("2,1,1.5:0.6,0,0.8")
    assert view.eye == (2.0, 1.0, 1.5) and view.target == (0.6, 0.0, 0.8)
    for bad in ("sideways", "1,2:3,4,5", "1,2,3", "a,b,c:1,2,3", "1,1,1:1,1,1"):
        with pytest.raises(argparse.ArgumentTypeError):
            ParseCameraView(bad)
    parser = cli.MakeParser()
    with pytest.raises(SystemExit) as exit_:
        parser.parse_args(["show", "lift", "--html", "x", "--camera", "up"])
    assert exit_.value.code == exits.EXIT_USAGE


def test_capsys_names_the_camera_option(capsys):
    with pytest.raises(SystemExit):
        cli.MakeParser().parse_args(
            ["simulate", "lift", "--record", "x.html", "--camera", "0,0"]
        )
    assert "--camera" in capsys.readouterr().err


def test_framed_camera_sees_every_point():
    scenario = LoadScenario("push")
    points = np.array([[0.1, -0.3, 1.0], [0.3, -0.25, 0.9]])
    eye, target = FramedCameraPose(scenario, points=points)
    forward = (target - eye) / np.linalg.norm(target - eye)
    np.testing.assert_allclose(-forward, ViewDirection(scenario, CameraView()))
    half_fov = np.radians(MESHCAT_FOV_Y) / 2
    for p in [scenario.x_f, scenario.x_d, *points]:
        v = np.asarray(p) - eye
        # Inside the vertical field of view (the horizontal one is wider).
        up = np.cross(RightOf(-forward), forward)
        angle = np.arctan2(abs(v @ up), v @ forward)
        assert v @ forward > 0 and angle < half_fov
    # The baseline's offset is across the view: at the same depth.
    assert abs(RightOf(-forward) @ forward) < 1e-12
