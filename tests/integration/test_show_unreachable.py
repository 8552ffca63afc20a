"""`incapability show` when IK fails: the scene is still drawn, with the
failing target marked, and the command exits 2 naming the field."""

import numpy as np
from browser import RecordingPage

from incapability.diagrams.cli import main as cli

FAR = """\
name: far_lift
attempt: lift a cup out of reach
reason: it is too far
scene: package://incapability/scenes/lift.sdf
task_object: {body: cup, joint: free}
incapable: {mass: 15.0}
capable: {mass: 0.25}
x_f: [1.65, -0.20, 0.76]
displacement: [0.0, 0.0, 0.2]
approach_offset: [-0.08, 0.0, 0.0]
grasp: {width: 0.07, force: 200.0}
"""


def _Magentas(image, uv, radius=40):
    """The unreachable marker's magenta near (u, v) (x_f's own marker is
    yellow, x_d's lime: neither is magenta)."""
    r, g, b = np.moveaxis(image, -1, 0)
    h, w = image.shape[:2]
    v, u = np.mgrid[:h, :w]
    near = (u - uv[0]) ** 2 + (v - uv[1]) ** 2 < radius**2
    return ((r > 0.45) & (b > 0.45) & (g < 0.35) & near).sum()


def test_show_draws_the_scene_and_marks_an_unreachable_x_f(tmp_path, capsys):
    task = tmp_path / "far.yaml"
    task.write_text(FAR)
    html = tmp_path / "far.html"
    assert cli.main(["show", str(task), "--html", str(html)]) == 2
    captured = capsys.readouterr()
    assert "wrote" in captured.out and html.is_file()
    assert "field 'x_f'" in captured.err
    with RecordingPage(html) as page:
        page.Seek(1.0)
        text = page.Text()
        image = page.Frame()
        uv = page.Project([1.65, -0.20, 0.76])
    assert "cannot reach: x_f" in text
    assert 0 < uv[0] < 1024 and 0 < uv[1] < 768
    assert _Magentas(image, uv) > 100
