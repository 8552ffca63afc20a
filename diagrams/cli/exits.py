"""Exit codes and what a stop signal does, for every command.

==========  ==========================================================
code        meaning
==========  ==========================================================
0           done
1           the command ran but could not do its job (no plan found)
2           bad input: a usage error, a malformed file, a wrong field
3 to 7      ``simulate`` only: the run did not do what it was built to do
            (its verdict, ``diagrams.reaction_run.Outcome``: 3 the hand
            never reached x_f, 4 x_f detected far from the scenario's,
            5 never stuck, 6 a capable run away from x_d, 7 cut short)
128 + N     ended by signal N: 130 SIGINT, 143 SIGTERM, 141 a closed
            stdout; nothing is half-written, and the message lists what
            was written before the signal
==========  ==========================================================

``CommandRun`` owns one command's signals and turns what the command
returned or raised into its exit code.
"""

import contextlib
import logging
import os
import signal
import sys
from pathlib import Path

from incapability.models import InputError

EXIT_OK = 0
EXIT_FAILED = 1
EXIT_USAGE = 2
# The signals that end a command early.
STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


class CommandRun:
    """The signals of one command and its exit code.

    While the command runs, SIGINT and SIGTERM are remembered and raise
    KeyboardInterrupt at the next Python instruction (``Raising``), so that
    atomic writes remove their temporary files; while a simulation runs
    they only set a flag that its monitor polls (``Polling``), since an
    exception raised inside a solver's callback would be taken for a
    solver failure. Once a signal has arrived, log records are dropped: a
    solver or planner that reports the interruption as its own failure
    (with a traceback) is not failing, it is being stopped.
    """

    def __init__(self):
        # The stop signals received so far.
        self.received: list[int] = []

    def _Raise(self, signum, frame):
        self.received.append(signum)
        raise KeyboardInterrupt

    @contextlib.contextmanager
    def _Handlers(self, handler):
        previous = {s: signal.signal(s, handler) for s in STOP_SIGNALS}
        try:
            yield
        finally:
            for s, old in previous.items():
                signal.signal(s, old)

    @contextlib.contextmanager
    def Polling(self):
        """Yields ``should_stop()``: True once a stop signal has arrived
        inside the ``with`` block."""
        flag = []

        def Handle(signum, frame):
            self.received.append(signum)
            flag.append(signum)

        with self._Handlers(Handle):
            yield lambda: bool(flag)

    def Forget(self):
        """A live view ended by Ctrl-C: that is how it ends, not an
        interruption."""
        self.received.clear()

    def filter(self, record) -> bool:
        """A logging filter: nothing is logged after a stop signal."""
        return not self.received

    def Run(self, args) -> int:
        """Runs ``args.run(args)``; returns the command's exit code."""
        from incapability.diagrams.outputs.io import WrittenFiles

        written_before = len(WrittenFiles())
        for handler in logging.getLogger().handlers:
            handler.addFilter(self)
        try:
            with self._Handlers(self._Raise):
                try:
                    code = args.run(args)
                    sys.stdout.flush()
                except BaseException as e:
                    if self.received or isinstance(e, KeyboardInterrupt):
                        return self._Interrupted(written_before)
                    if isinstance(e, BrokenPipeError):
                        return _BrokenPipe()
                    if isinstance(
                        e, (InputError, FileNotFoundError, IsADirectoryError)
                    ):
                        return _Error(args, e)
                    raise
            if self.received:
                return self._Interrupted(written_before)
            return code
        finally:
            for handler in logging.getLogger().handlers:
                handler.removeFilter(self)

    def _Interrupted(self, written_before: int) -> int:
        """Says what an interrupted command left behind; returns 128 + the
        first signal received."""
        from incapability.diagrams.outputs.io import WrittenFiles

        signum = self.received[0] if self.received else signal.SIGINT
        written = WrittenFiles()[written_before:]
        left = (
            "wrote " + ", ".join(map(str, written)) + " before it"
            if written
            else "no output was written (nothing is half-written)"
        )
        name = signal.Signals(signum).name
        print(f"incapability: interrupted by {name}; {left}", file=sys.stderr)
        return 128 + signum


def _Error(args, e: BaseException) -> int:
    message = str(e)
    task = getattr(args, "task", None)
    if isinstance(task, str):
        file = task.partition(":")[0]
        if Path(file).is_file() and file not in message:
            message = f"{task}: {message}"
    print(f"incapability: error: {message}", file=sys.stderr)
    return EXIT_USAGE


def _BrokenPipe() -> int:
    """The reader of stdout went away (``… | head -1``): stop quietly."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())
    return 128 + signal.SIGPIPE
