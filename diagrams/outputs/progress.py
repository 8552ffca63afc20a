"""A one-line progress bar with an estimated time to completion.

``Progress(total, label)`` is called (or its ``Step``) once per finished
step of a long command (``report``, ``compare``, ``sweep``) and writes
``label [ 3/18]  17% ETA 0:04 lift q l2`` to standard error: on one line
rewritten with a carriage return when the stream is a terminal, one line
per step otherwise (a log file, a pipe, a test). The ETA assumes the
remaining steps take the mean time of the finished ones.
"""

import math
import shutil
import sys
import time


def FormatDuration(seconds: float) -> str:
    """``m:ss`` (``h:mm:ss`` from an hour on), rounded to the nearest
    second; ``-:--`` when unknown (NaN, infinite or negative)."""
    if not (math.isfinite(seconds) and seconds >= 0):
        return "-:--"
    minutes, s = divmod(round(seconds), 60)
    hours, m = divmod(minutes, 60)
    return f"{hours}:{m:02d}:{s:02d}" if hours else f"{m}:{s:02d}"


def FormatProgress(done: int, total: int, elapsed_s: float, what: str) -> str:
    """``[done/total] percent% ETA m:ss what``.

    The ETA is elapsed_s / done · (total − done), the remaining steps at
    the mean time per finished step; unknown (``-:--``) before the first.
    ``done`` is right-aligned to the width of ``total`` and the percentage
    to three digits, so that consecutive lines line up.
    """
    width = len(str(total))
    percent = 100 * done // total if total > 0 else 100
    remaining = max(total - done, 0)
    eta = elapsed_s / done * remaining if done > 0 else math.nan
    line = f"[{done:>{width}}/{total}] {percent:3d}% ETA {FormatDuration(eta)}"
    return f"{line} {what}" if what else line


class Progress:
    """Writes a FormatProgress line to ``stream`` at each ``Step(what)``
    (also ``progress(what)``, so that it can be passed as a callback).

    As a context manager it ends the line it rewrites on exit, so that an
    error message or the next output starts on a line of its own.

    Args:
        total: the number of steps.
        label: written before each line (the command's name); may be "".
        stream: where to write; standard error by default.
        clock: seconds, monotonic (for tests).
    """

    def __init__(
        self, total: int, label: str = "", stream=None, clock=time.monotonic
    ):
        self._total = total
        self._label = label
        self._stream = sys.stderr if stream is None else stream
        self._clock = clock
        self._start = clock()
        self._done = 0
        isatty = getattr(self._stream, "isatty", None)
        self._rewrite = bool(isatty and isatty())
        # The length of the line last written with \r and not yet ended.
        self._open = 0

    def Step(self, what: str = "") -> str:
        """Counts one finished step, named ``what``; returns the line."""
        self._done += 1
        line = FormatProgress(
            self._done, self._total, self._clock() - self._start, what
        )
        if self._label:
            line = f"{self._label} {line}"
        if self._rewrite:
            columns = shutil.get_terminal_size().columns
            line = line[: max(columns - 1, 1)]
            # Spaces over the rest of a longer previous line.
            self._stream.write("\r" + line.ljust(self._open))
            self._open = len(line)
            if self._done >= self._total:
                self.Close()
        else:
            self._stream.write(line + "\n")
        self._stream.flush()
        return line

    __call__ = Step

    def Close(self):
        """Ends the line being rewritten, if any."""
        if self._open:
            self._stream.write("\n")
            self._stream.flush()
            self._open = 0

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.Close()
        return False
