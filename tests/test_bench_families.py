"""The benchmark's scene families: the direction labels."""

from incapability.diagrams.bench.families import DirectionLabel


def test_direction_labels():
    assert DirectionLabel([0, 0, 0.2]) == "up"
    assert DirectionLabel([0, 0.05, -0.1]) == "down"
    assert DirectionLabel([-0.2, 0, 0]) == "back"
    assert DirectionLabel([0.1, 0.1, 0]) == "forward-left"
    assert DirectionLabel([0.0, -0.2, 0.0]) == "right"
