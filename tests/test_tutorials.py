"""The tutorials run top to bottom (in smoke mode, in a temporary
directory, with Drake's deprecation warnings as errors)."""

from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

TUTORIALS = sorted((Path(__file__).parents[1] / "tutorials").glob("*.ipynb"))
_STRICT = """import warnings
from pydrake.common.deprecation import DrakeDeprecationWarning
warnings.simplefilter("error", DrakeDeprecationWarning)"""


def test_there_are_four_tutorials():
    assert [t.stem[:2] for t in TUTORIALS] == ["01", "02", "03", "04"]


@pytest.mark.slow
@pytest.mark.parametrize("path", TUTORIALS, ids=lambda p: p.stem)
def test_tutorial_runs(path, tmp_path, monkeypatch):
    notebook = nbformat.read(path, as_version=4)
    # Outputs are cleared in the repository (Drake's convention).
    for cell in notebook.cells:
        if cell.cell_type == "code":
            assert not cell.outputs and cell.execution_count is None
    notebook.cells.insert(0, nbformat.v4.new_code_cell(_STRICT))
    monkeypatch.setenv("INCAPABILITY_SMOKE", "1")
    monkeypatch.setenv("MPLBACKEND", "Agg")
    NotebookClient(
        notebook,
        timeout=600,
        kernel_name="python3",
        resources={"metadata": {"path": str(tmp_path)}},
    ).execute()
    # It ran without error (execute raises otherwise) and reported results.
    code = [c for c in notebook.cells[1:] if c.cell_type == "code"]
    assert sum(bool(c.outputs) for c in code) >= 2
