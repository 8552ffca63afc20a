"""`incapability sweep`'s figure: the λ × α grid of motion magnitude and
alignment, from hand-made rows, and as the command writes it."""

import io
import subprocess
import sys

import numpy as np
import pytest
from PIL import Image

import incapability.diagrams.outputs.figures as mut
from incapability.diagrams.studies.comparison import (
    BODY_POINTS,
    ComparisonRow,
    MakeSweepGrid,
)


def _Row(lam, alpha, motion, cos=1.0, success=True) -> ComparisonRow:
    """A sweep row with these body-point displacements (m)."""
    motion = {
        b: list(map(float, v)) for b, v in zip(BODY_POINTS, motion, strict=True)
    }
    return ComparisonRow(
        task="lift",
        cost="ee",
        distance="proj",
        lam=lam,
        alpha=alpha,
        success=success,
        status="ok" if success else "failed",
        motion=motion,
        magnitude={b: float(np.linalg.norm(v)) for b, v in motion.items()},
        alignment={b: cos for b in BODY_POINTS},
        mean_alignment=cos if success else np.nan,
        max_ee_drift=0.0,
        objective=0.0,
        solve_time_s=0.1,
    )


def _Rows(scale=1.0):
    still = [(0, 0, 0)] * 3
    return [
        # Mean of (0.3, 0, 0), (0, 0.3, 0), (0, 0, 0.3): |(0.1,)*3| = 0.1√3.
        _Row(20, 0.3, [(0.3 * scale, 0, 0), (0, 0.3, 0), (0, 0, 0.3)], 0.5),
        # Mean (0, 0, 0.2): 0.2.
        _Row(10, 0.3, [(0, 0, 0), (0, 0, 0), (0, 0, 0.6)], -0.25),
        _Row(10, 0.0, [(0, 0, 0.3)] * 3, 1.0),
        _Row(20, 0.0, still, success=False),
    ]


def test_grid_is_arranged_by_lambda_and_alpha():
    grid = MakeSweepGrid(_Rows())
    assert (grid.task, grid.cost, grid.distance) == ("lift", "ee", "proj")
    assert grid.lambdas == [10, 20] and grid.alphas == [0.0, 0.3]
    np.testing.assert_allclose(
        grid.magnitude, [[0.3, 0.2], [np.nan, 0.1 * np.sqrt(3)]]
    )
    np.testing.assert_allclose(grid.alignment, [[1.0, -0.25], [np.nan, 0.5]])


def _Decode(png: bytes) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"))


def test_png_has_the_figure_size_and_depends_on_the_data():
    png = mut.SweepPng(MakeSweepGrid(_Rows()))
    assert png.startswith(b"\x89PNG")
    width, height = (round(mut.SWEEP_DPI * x) for x in mut.SWEEP_FIGSIZE)
    image = _Decode(png)
    assert image.shape == (height, width, 3)
    # Not blank: coloured cells beside the white background.
    assert len(np.unique(image.reshape(-1, 3), axis=0)) > 50
    # One cell's motion changed: another image of the same size.
    other = _Decode(mut.SweepPng(MakeSweepGrid(_Rows(scale=2.0))))
    assert other.shape == image.shape
    assert np.any(other != image)


def test_an_all_failed_sweep_still_draws():
    rows = [_Row(10, 0, [(0, 0, 0)] * 3, success=False)]
    assert mut.SweepPng(MakeSweepGrid(rows)).startswith(b"\x89PNG")


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    out = tmp_path_factory.mktemp("sweep")
    result = subprocess.run(
        [
            sys.executable,
            "-m",
            "incapability.diagrams.cli",
            *("sweep", "--task", "lift", "--knots", "4", "--out", str(out)),
        ],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, result.stderr
    return result, out


def test_sweep_writes_the_figure_beside_the_tables(sweep):
    _, out = sweep
    stem = out / "sweep_lift_ee_proj"
    for suffix in (".csv", ".md", ".png"):
        assert stem.with_suffix(suffix).exists(), suffix
    image = _Decode(stem.with_suffix(".png").read_bytes())
    width, height = (round(mut.SWEEP_DPI * x) for x in mut.SWEEP_FIGSIZE)
    assert image.shape == (height, width, 3)
    # The paper's fixed-base setting beside it; on lift the base is fixed,
    # so the two grids are the same plans.
    fixed = out / "sweep_lift_ee_proj_fixed_base.png"
    assert _Decode(fixed.read_bytes()).shape == (height, width, 3)


def test_sweep_shows_progress_on_stderr_only(sweep):
    result, _ = sweep
    lines = [
        line for line in result.stderr.splitlines() if line.startswith("sweep")
    ]
    # Not a terminal: one line per plan of the 5 × 5 grid, in full and in
    # fixed-base kinematics (the paper's).
    assert len(lines) == 50
    assert lines[0].startswith("sweep [ 1/50]   2% ETA ")
    assert lines[0].endswith(" lift λ 10 α 0")
    assert lines[-1].startswith("sweep [50/50] 100% ETA 0:00 ")
    assert lines[-1].endswith(" lift λ 160 α 2 (fixed_base)")
    assert "ETA" not in result.stdout
    assert "| lift | ee | proj | 10 | 0 | full |" in result.stdout
    assert "| lift | ee | proj | 10 | 0 | fixed base (paper) |" in result.stdout
