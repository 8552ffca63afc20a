"""The corpus of robot-description pathologies (tests/robots/), for the
tests: each fixture's fix is its lines marked "# fix" (removed in the copy
without the fix), or, where the fix is a default, a commented-out line
marked "# unfixed" (uncommented in that copy)."""

import re
from pathlib import Path

CORPUS = Path(__file__).resolve().parent / "robots"


def Fixture(name: str, tmp_path: Path, *, fixed: bool = True) -> str:
    """The fixture's description file: as written, or a copy in
    ``tmp_path`` without its "# fix" lines and with its "# unfixed" lines
    uncommented (its relative paths made absolute)."""
    if fixed:
        return str(CORPUS / f"{name}.yaml")
    text = (CORPUS / f"{name}.yaml").read_text()
    assert "# fix" in text or "# unfixed" in text, f"{name} has no fix"
    lines = [
        re.sub(r"^(\s*)# (.*?)\s*# unfixed$", r"\1\2", ln)
        for ln in text.splitlines()
        if not ln.endswith("# fix")
    ]
    text = "\n".join(lines) + "\n"
    text = re.sub(
        r"^model: (?!package://)(\S+)$",
        lambda m: f"model: {CORPUS / m.group(1)}",
        text,
        flags=re.M,
    )
    text = re.sub(
        r"^package_xmls: \[(\S+)\]$",
        lambda m: f"package_xmls: [{(CORPUS / m.group(1)).resolve()}]",
        text,
        flags=re.M,
    )
    path = tmp_path / f"{name}.yaml"
    path.write_text(text)
    return str(path)
