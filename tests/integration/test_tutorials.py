"""The tutorials run top to bottom (in smoke mode, in a temporary
directory, with Drake's deprecation warnings as errors)."""

import shutil
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

from incapability.diagrams.reaction import MakeReactionDiagram
from incapability.models.scenario import LoadScenario

FOLDER = Path(__file__).parents[2] / "tutorials"
TUTORIALS = sorted(FOLDER.glob("*.ipynb"))
# Tutorial 01 shows this drawing where Graphviz's `dot` is not installed.
SHIPPED_DIAGRAM = FOLDER / "images" / "diagram_reaction_lift.svg"
_STRICT = """import warnings
from pydrake.common.deprecation import DrakeDeprecationWarning
warnings.simplefilter("error", DrakeDeprecationWarning)"""


def _Execute(path: Path, folder: Path):
    """Runs the notebook at ``path`` in ``folder`` (a copy of its images
    beside it, as in tutorials/) and returns it with its outputs."""
    notebook = nbformat.read(path, as_version=4)
    # Outputs are cleared in the repository (Drake's convention).
    for cell in notebook.cells:
        if cell.cell_type == "code":
            assert not cell.outputs and cell.execution_count is None
    notebook.cells.insert(0, nbformat.v4.new_code_cell(_STRICT))
    shutil.copytree(FOLDER / "images", folder / "images")
    with pytest.MonkeyPatch.context() as env:
        env.setenv("INCAPABILITY_SMOKE", "1")
        env.setenv("MPLBACKEND", "Agg")
        NotebookClient(
            notebook,
            timeout=600,
            kernel_name="python3",
            resources={"metadata": {"path": str(folder)}},
        ).execute()
    return notebook


@pytest.fixture(scope="module")
def executed(tmp_path_factory):
    """Executes each tutorial once per module; returns (notebook, folder)."""
    cache = {}

    def Execute(path):
        if path not in cache:
            folder = tmp_path_factory.mktemp(path.stem)
            cache[path] = (_Execute(path, folder), folder)
        return cache[path]

    return Execute


def _Outputs(notebook, mime: str) -> list[str]:
    return [
        output["data"][mime]
        for cell in notebook.cells
        if cell.cell_type == "code"
        for output in cell.outputs
        if mime in output.get("data", {})
    ]


def _DiagramNames() -> list[str]:
    diagram = MakeReactionDiagram(LoadScenario("lift"))
    systems = [f"name={s.get_name()}" for s in diagram.GetSystems()]
    ports = [
        diagram.get_output_port(i).get_name()
        for i in range(diagram.num_output_ports())
    ]
    return systems + ports


def test_there_are_four_tutorials():
    assert [t.stem[:2] for t in TUTORIALS] == ["01", "02", "03", "04"]


def test_shipped_diagram_drawing_is_current():
    # If this fails, run tutorial 01 with Graphviz installed and copy
    # tutorial_output/reaction_diagram.svg to tutorials/images/.
    drawing = SHIPPED_DIAGRAM.read_text()
    assert drawing.lstrip().startswith("<?xml")
    missing = [name for name in _DiagramNames() if name not in drawing]
    assert not missing


@pytest.mark.slow
@pytest.mark.parametrize("path", TUTORIALS, ids=lambda p: p.stem)
def test_tutorial_runs(path, executed):
    notebook, _ = executed(path)
    # It ran without error (execute raises otherwise) and reported results.
    code = [c for c in notebook.cells[1:] if c.cell_type == "code"]
    assert sum(bool(c.outputs) for c in code) >= 2
    # No warning reached the reader (Drake's INFO log lines are not ones).
    for cell in code:
        for output in cell.outputs:
            if output.get("name") == "stderr":
                assert "Warning" not in output["text"], output["text"]


@pytest.mark.slow
def test_tutorial_01_draws_the_diagram(executed):
    notebook, folder = executed(TUTORIALS[0])
    (svg,) = _Outputs(notebook, "image/svg+xml")
    assert all(name in svg for name in _DiagramNames())
    output = folder / "tutorial_output"
    source = (output / "reaction_diagram.dot").read_text()
    assert source.startswith("digraph")
    if shutil.which("dot"):
        # Drawn afresh here (else the notebook shows SHIPPED_DIAGRAM).
        drawn = (output / "reaction_diagram.svg").read_text()
        assert all(name in drawn for name in _DiagramNames())
    # And it plays the recording inline.
    assert any("<iframe srcdoc=" in h for h in _Outputs(notebook, "text/html"))
