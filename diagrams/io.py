"""Writing output files so that an interrupted run never leaves half a file."""

import os
import tempfile
from pathlib import Path


def WriteTextAtomically(path: str | os.PathLike, text: str) -> Path:
    """Writes ``text`` to a temporary file beside ``path``, then renames it.

    Missing parent directories are created. Returns the absolute path.
    """
    path = Path(path).resolve()
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path
