"""One frame of each README recording, as a PNG, and how long it took.

For each task (default: lift and push), records the reaction as
``incapability simulate TASK --record OUT/TASK.html`` does, opens the HTML
in headless Chromium (tests/browser.py's ``RecordingPage``), seeks it to
the end of the first attempt (where the body points have moved farthest
from ξ_0, the ghost shows and the caption reads "attempt 1 of 3"), and
saves the frame as ``tutorials/images/TASK_recording.png``. Prints a
table of the simulation and screenshot times. Regenerate the README's
pictures with

    .venv/bin/python benchmarks/recording_frames.py
"""

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from browser import RecordingPage  # noqa: E402

from incapability.diagrams.outputs.io import WriteAtomically  # noqa: E402
from incapability.diagrams.outputs.recording import (  # noqa: E402
    MakeMeshcat,
    RecordReaction,
)
from incapability.models.scenario import LoadScenario  # noqa: E402

# Seconds before the end of the first attempt at which the frame is taken.
BEFORE_END = 0.05


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--tasks", nargs="+", default=["lift", "push"])
    parser.add_argument(
        "--out",
        default=str(ROOT / "out"),
        help="where the HTML recordings go (default: out/)",
    )
    parser.add_argument(
        "--images",
        default=str(ROOT / "tutorials" / "images"),
        help="where the PNG frames go (default: tutorials/images/)",
    )
    args = parser.parse_args(argv)
    print("| task | simulate + record, s | frame, s | caption | PNG |")
    print("|---|---:|---:|---|---|")
    for task in args.tasks:
        t0 = time.perf_counter()
        meshcat = MakeMeshcat()
        recording = RecordReaction(LoadScenario(task), meshcat)
        html = WriteAtomically(
            Path(args.out) / f"{task}.html", recording.Html(meshcat)
        )
        t1 = time.perf_counter()
        (attempt,) = [
            p for p in recording[0]["phases"] if p["name"] == "attempt_1"
        ]
        png = Path(args.images) / f"{task}_recording.png"
        png.parent.mkdir(parents=True, exist_ok=True)
        with RecordingPage(html) as page:
            page.Seek(attempt["end"] - BEFORE_END)
            page.Frame(png)
            caption = page.Caption(0)
        t2 = time.perf_counter()
        print(f"| {task} | {t1 - t0:.1f} | {t2 - t1:.1f} | {caption} | {png} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
