"""Writing output files so that an interrupted run never leaves half a file."""

import json
import math
import os
import tempfile
from pathlib import Path


def WriteAtomically(path: str | os.PathLike, data: str | bytes) -> Path:
    """Writes ``data`` to a temporary file beside ``path``, then renames it.

    Missing parent directories are created. Returns the absolute path.
    """
    path = Path(path).resolve()
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        mode, kwargs = (
            ("wb", {})
            if isinstance(data, bytes)
            else (
                "w",
                {"encoding": "utf-8"},
            )
        )
        with os.fdopen(fd, mode, **kwargs) as f:
            f.write(data)
        # mkstemp makes the file private; give it the usual permissions.
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def FiniteOrNone(x):
    """JSON has no NaN or inf: they become null."""
    x = float(x)
    return x if math.isfinite(x) else None


def WriteJson(path: str | os.PathLike, value) -> Path:
    """Writes ``value`` as indented JSON (NaN and inf are not allowed)."""
    return WriteAtomically(
        path, json.dumps(value, indent=2, allow_nan=False) + "\n"
    )
