"""The command line, run as a user would, in a subprocess."""

import re
import subprocess
import sys

from incapability.models.scenario import BuiltinTaskNames


def _Run(*args, cwd=None):
    return subprocess.run(
        [sys.executable, "-m", "incapability.diagrams.cli", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=300,
    )


def test_tasks():
    result = _Run("tasks")
    assert result.returncode == 0, result.stderr
    lines = result.stdout.strip().splitlines()
    assert [line.split()[0] for line in lines] == BuiltinTaskNames()
    assert "base fixed" in lines[0] and "base moves" in lines[1]


def test_show_writes_self_contained_html(tmp_path):
    out = tmp_path / "sub" / "lift.html"
    result = _Run("show", "lift", "--html", str(out))
    assert result.returncode == 0, result.stderr
    html = out.read_text()
    assert len(html) > 100_000
    # Self-contained: every script is inline, no tag loads a URL.
    assert not re.search(r"<script[^>]+src=", html)
    assert not re.search(r"<link[^>]+href=[\"']https?:", html)


def test_unknown_task_is_a_usage_error(tmp_path):
    result = _Run("show", "lfit", "--html", str(tmp_path / "x.html"))
    assert result.returncode == 2
    assert "unknown task 'lfit'" in result.stderr
    assert "Traceback" not in result.stderr
    assert not (tmp_path / "x.html").exists()
