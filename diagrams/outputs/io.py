"""Writing output files so that an interrupted run never leaves half a file."""

import contextlib
import json
import math
import os
import tempfile
from pathlib import Path

from incapability.models import InputError

# Every file this process has written, in order (for an interrupted
# command to say exactly what it left behind).
_written: list[Path] = []


class OutputError(InputError):
    """An output file cannot be written where the user asked (a path through
    a file, a read-only folder, a full disk, an empty name)."""


def WrittenFiles() -> list[Path]:
    """The files written so far by this process, oldest first."""
    return list(_written)


def _CannotWrite(path, e: OSError) -> OutputError:
    reason = e.strerror or type(e).__name__
    return OutputError(f"cannot write {path}: {reason}")


@contextlib.contextmanager
def AtomicPath(path: str | os.PathLike, suffix: str = ""):
    """Yields a temporary path beside ``path`` to write to; on success it
    gets the usual permissions and is renamed to ``path``, on any error or
    interrupt (Ctrl-C, SIGTERM) it is removed. Missing parent directories
    are created. A path that cannot be written raises OutputError naming
    it; a path that exists is left intact until the new file replaces it."""
    if not str(path):
        raise OutputError("an output path is empty")
    path = Path(path).resolve()
    if path.is_dir():
        raise OutputError(f"cannot write {path}: it is a directory")
    tmp = None
    try:
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            fd, tmp = tempfile.mkstemp(
                prefix=f".{path.name}.", suffix=suffix, dir=path.parent
            )
            os.close(fd)
        except OSError as e:
            raise _CannotWrite(path, e) from None
        try:
            yield Path(tmp)
            # mkstemp makes the file private; give it the usual permissions.
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(tmp, 0o666 & ~umask)
            if _staged is not None:
                _staged.append((Path(tmp), path))
            else:
                os.replace(tmp, path)
                _written.append(path)
            tmp = None
        except OSError as e:
            raise _CannotWrite(path, e) from None
    finally:
        if tmp is not None:
            Path(tmp).unlink(missing_ok=True)


# While WrittenTogether is active: the (temporary, final) paths written.
_staged: list[tuple[Path, Path]] | None = None


@contextlib.contextmanager
def WrittenTogether():
    """Every file written (through AtomicPath) inside the block stays a
    temporary file until the block ends without error; then all are
    renamed into place, in the order written. On an error or interrupt,
    none is: a command's outputs appear all together or not at all (a
    report's PNGs never mix with an older REPORT.md)."""
    global _staged
    if _staged is not None:
        yield
        return
    _staged = pending = []
    try:
        yield
        _staged = None
        while pending:
            tmp, path = pending[0]
            try:
                os.replace(tmp, path)
            except OSError as e:
                raise _CannotWrite(path, e) from None
            pending.pop(0)
            _written.append(path)
    finally:
        _staged = None
        for tmp, _ in pending:
            tmp.unlink(missing_ok=True)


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
