"""Bounded reading of a user's YAML file.

Every reader of a user's YAML file (a scenario, a robot description) goes
through ``LoadYamlText``: it bounds the file's size, requires UTF-8, and
refuses YAML anchors and aliases, whose nested expansion lets a 1 KB file
grow to gigabytes in the loader. Its errors name the file (and, for bad
bytes, the position).
"""

import re
from pathlib import Path

from incapability.models import InputError

# The largest YAML file read, bytes: a scenario or a robot is a few KB.
MAX_YAML_BYTES = 1 << 20
# An alias (*name) or an anchor (&name) outside quotes and comments.
_ALIAS = re.compile(r"(^|[\s\[\{,:\-?])([*&])[^\s,\[\]\{\}]+")


def _StripQuotedAndComments(line: str) -> str:
    out, quote = [], None
    for ch in line:
        if quote:
            if ch == quote:
                quote = None
            out.append(" ")
        elif ch in "'\"":
            quote = ch
            out.append(" ")
        elif ch == "#":
            break
        else:
            out.append(ch)
    return "".join(out)


def LoadYamlText(filename: str, *, error=InputError) -> str:
    """Returns the text of a YAML file, or raises ``error`` saying what is
    wrong with it (too large, not UTF-8, anchors or aliases)."""
    path = Path(filename)
    try:
        size = path.stat().st_size
        if size > MAX_YAML_BYTES:
            raise error(
                f"{filename}: {size} bytes; a YAML input may have at most "
                f"{MAX_YAML_BYTES} bytes"
            )
        data = path.read_bytes()
    except OSError as e:
        raise error(f"{filename}: cannot be read: {e.strerror}") from None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as e:
        line = data[: e.start].count(b"\n") + 1
        raise error(
            f"{filename}: line {line}: byte {e.start} is not UTF-8"
        ) from None
    for number, line in enumerate(text.splitlines(), start=1):
        match = _ALIAS.search(_StripQuotedAndComments(line))
        if match:
            kind = "alias" if match.group(2) == "*" else "anchor"
            raise error(
                f"{filename}: line {number}: YAML {kind}s are not supported "
                "in input files (write the value out)"
            )
    return text
