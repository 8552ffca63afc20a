"""Writing output files so that an interrupted run never leaves half a file."""

import contextlib
import json
import math
import os
import tempfile
from pathlib import Path


@contextlib.contextmanager
def AtomicPath(path: str | os.PathLike, suffix: str = ""):
    """Yields a temporary path beside ``path`` to write to; on success it
    gets the usual permissions and is renamed to ``path``, on any error or
    interrupt it is removed. Missing parent directories are created."""
    path = Path(path).resolve()
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(
        prefix=f".{path.name}.", suffix=suffix, dir=path.parent
    )
    os.close(fd)
    try:
        yield Path(tmp)
        # mkstemp makes the file private; give it the usual permissions.
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def WriteAtomically(path: str | os.PathLike, data: str | bytes) -> Path:
    """Writes ``data`` to a temporary file beside ``path``, then renames it
    (see AtomicPath). Returns the absolute path."""
    with AtomicPath(path) as tmp:
        if isinstance(data, bytes):
            tmp.write_bytes(data)
        else:
            tmp.write_text(data, encoding="utf-8")
    return Path(path).resolve()


def FiniteOrNone(x):
    """JSON has no NaN or inf: they become null."""
    x = float(x)
    return x if math.isfinite(x) else None


def WriteJson(path: str | os.PathLike, value) -> Path:
    """Writes ``value`` as indented JSON (NaN and inf are not allowed)."""
    return WriteAtomically(
        path, json.dumps(value, indent=2, allow_nan=False) + "\n"
    )
