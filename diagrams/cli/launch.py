"""The ``incapability`` command's entry point.

Loading Drake takes a second or two; a Ctrl-C or SIGTERM in that time ends
the command at once with exit code 128 + the signal and a one-line
message (nothing has been written yet), instead of a traceback from inside
an import. Then ``incapability.diagrams.cli.main`` takes over the signals
(``exits.CommandRun``).
"""

import os
import signal
import sys


def _ExitNow(signum, frame):
    """Ends the process at once: an exception raised here could land in
    the initialisation of a compiled module, which reports it as an
    ImportError with a traceback. Nothing has been written yet."""
    name = signal.Signals(signum).name
    sys.stderr.write(
        f"incapability: interrupted by {name} while starting; no output "
        "was written\n"
    )
    sys.stderr.flush()
    os._exit(128 + signum)


def main(argv=None) -> int:
    for s in (signal.SIGINT, signal.SIGTERM):
        signal.signal(s, _ExitNow)
    from incapability.diagrams.cli.main import main as cli_main

    return cli_main(argv)


if __name__ == "__main__":
    sys.exit(main())
