"""One frame of each README recording, as a PNG, and how long it took.

For each task (default: lift and push), runs and records the reaction as
``incapability simulate TASK --record OUT/TASK.html`` does, and with
``--compare-baseline`` the attempt beside the baseline; opens the HTML in
headless Chromium (tests/browser.py's ``RecordingPage``), lets it
autoplay from the start (no seeking) until late in the first attempt
(where the body points have moved far from ξ_0, the ghost shows and the
caption reads "attempt 1 of 3: trying"), pauses there and saves the frame as
``tutorials/images/TASK_recording.png`` (``lift_vs_baseline.png``).
Prints a table of the times, the frame's time and its caption.
Regenerate the README's pictures with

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
from incapability.diagrams.reaction_run import RunReaction  # noqa: E402
from incapability.models.scenario import LoadScenario  # noqa: E402

# Where in the first attempt the frame is taken (0: start, 1: end).
INTO_ATTEMPT = 0.5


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
    print(
        "| recording | simulate + record, s | frame, s | at, s | caption "
        "| PNG |"
    )
    print("|---|---:|---:|---:|---|---|")
    jobs = [(task, False) for task in args.tasks] + [("lift", True)]
    for task, compare in jobs:
        name = f"{task}_vs_baseline" if compare else task
        t0 = time.perf_counter()
        scenario = LoadScenario(task)
        baselines = [None, "repeated-failure"] if compare else [None]
        runs = [RunReaction(scenario, baseline=b) for b in baselines]
        meshcat = MakeMeshcat()
        recording = RecordReaction(scenario, runs, meshcat)
        html = WriteAtomically(
            Path(args.out) / f"{name}.html", recording.Html(meshcat)
        )
        t1 = time.perf_counter()
        (attempt,) = [
            p for p in recording.runs[0].phases if p.name == "attempt_1"
        ]
        start, end = (
            float(recording.timeline.Play(t))
            for t in (attempt.start, attempt.end)
        )
        png = Path(args.images) / f"{name}_recording.png"
        png.parent.mkdir(parents=True, exist_ok=True)
        with RecordingPage(html, autoplay=True) as page:
            at = page.PlayUntil(start + INTO_ATTEMPT * (end - start))
            page.Frame(png)
            caption = " | ".join(
                page.Caption(i) for i in range(len(runs))
            ).replace("|", "/")
        t2 = time.perf_counter()
        print(
            f"| {name} | {t1 - t0:.1f} | {t2 - t1:.1f} | {at:.2f} | "
            f"{caption} | {png} |"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
