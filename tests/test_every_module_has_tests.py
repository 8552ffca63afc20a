"""The promise of tests/README.md: every module has a test module named by
the rule there, so a module cannot land untested and a reader finds a
module's tests by its name."""

from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
PACKAGES = ("systems", "models", "diagrams")
# diagrams' sub-packages, whose module names repeat across them (report,
# show, video): their modules' tests carry the wing's name.
WINGS = ("bench", "cli", "outputs", "studies")


def TestModuleName(module):
    """The test module's file name for `module`, a path relative to the
    repository (e.g. diagrams/cli/plan.py -> test_cli_plan.py)."""
    parts = Path(module).with_suffix("").parts
    if len(parts) == 3 and parts[0] == "diagrams" and parts[1] in WINGS:
        return f"test_{parts[1]}_{parts[2]}.py"
    if len(parts) == 2:
        return f"test_{parts[1]}.py"
    raise ValueError(f"{module}: no test-module rule for this depth")


def Modules():
    for package in PACKAGES:
        for path in sorted((REPO / package).rglob("*.py")):
            if path.name not in ("__init__.py", "__main__.py"):
                yield path.relative_to(REPO).as_posix()


def test_the_rule_by_example():
    assert TestModuleName("systems/statics.py") == "test_statics.py"
    assert TestModuleName("diagrams/scene.py") == "test_scene.py"
    assert TestModuleName("diagrams/cli/plan.py") == "test_cli_plan.py"
    assert TestModuleName("diagrams/outputs/show.py") == "test_outputs_show.py"


def test_every_module_has_its_test_module():
    modules = list(Modules())
    assert "diagrams/studies/fill.py" in modules and len(modules) > 60
    missing = [
        f"{m} -> tests/{TestModuleName(m)}"
        for m in modules
        if not (REPO / "tests" / TestModuleName(m)).is_file()
    ]
    assert not missing, "modules without a test module:\n" + "\n".join(missing)
