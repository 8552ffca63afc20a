"""The one reader of a user's text file (YAML inputs, study answers, the
study manifest): its size is bounded, it must be UTF-8, and every error
names the file (and, for a bad byte, the line).
"""

from pathlib import Path

from incapability.models import InputError


def DecodeUserBytes(
    data: bytes, *, where: str, kind: str = "file", error=InputError
) -> str:
    """``data`` as UTF-8 text (a leading BOM dropped), or ``error`` naming
    ``where`` and the line of the first byte that is not UTF-8."""
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        line = data[: e.start].count(b"\n") + 1
        raise error(
            f"{where}: line {line}: byte {e.start} is not UTF-8 (the {kind} "
            "must be UTF-8 text)"
        ) from None


def ReadUserBytes(
    filename, *, max_bytes: int, kind: str = "file", error=InputError
) -> bytes:
    """The bytes of ``filename``, or ``error`` saying what is wrong with it
    (cannot be read, more than ``max_bytes`` bytes)."""
    path = Path(filename)
    try:
        size = path.stat().st_size
        if size > max_bytes:
            raise error(
                f"{filename}: {size} bytes; a {kind} may have at most "
                f"{max_bytes} bytes"
            )
        with path.open("rb") as f:
            data = f.read(max_bytes + 1)
    except OSError as e:
        raise error(f"{filename}: cannot be read: {e.strerror}") from None
    if len(data) > max_bytes:
        raise error(
            f"{filename}: more than {max_bytes} bytes; a {kind} may have at "
            f"most {max_bytes} bytes"
        )
    return data


def ReadUserText(
    filename, *, max_bytes: int, kind: str = "file", error=InputError
) -> str:
    """The text of ``filename``, or ``error`` saying what is wrong with it
    (cannot be read, more than ``max_bytes`` bytes, not UTF-8)."""
    data = ReadUserBytes(filename, max_bytes=max_bytes, kind=kind, error=error)
    return DecodeUserBytes(data, where=str(filename), kind=kind, error=error)
