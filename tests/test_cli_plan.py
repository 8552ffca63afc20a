"""The plan command: its text description of a motion."""

from incapability.diagrams.cli.plan import MotionText


def test_motion_text_names_axes_length_and_cosine():
    assert MotionText([0.0, 0.0, 0.1], [0.0, 0.0, 0.2]) == (
        "moves x +0.000  y +0.000  z +0.100  (0.100 m, cos +1.00)"
    )
    assert MotionText([0.03, -0.04, 0.0], [0.0, 0.2, 0.0]).endswith(
        "(0.050 m, cos -0.80)"
    )
    assert MotionText([0.0, 0.0, 0.0005], [1.0, 0.0, 0.0]).endswith("still)")
