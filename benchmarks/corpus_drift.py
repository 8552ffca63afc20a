"""Does the grasp hold through the reaction on the test corpus's arms?

Per robot description (default: the corpus's fixed arms that simulate
lift, tests/robots/), the incapable lift reaction (RunReaction): its
verdict, when stuck was detected, the hand's largest distance from the
measured x_f during the attempts and rewinds (``max_ee_drift_attempt``;
issue 19: ≤ 5 mm), the hand's largest motion in the cup's frame then
(``max_slip_attempt``), the cup's largest motion then, and the wall time.

    python benchmarks/corpus_drift.py
    python benchmarks/corpus_drift.py --robot tests/robots/mimic_fingers.yaml
"""

import argparse
import time
from pathlib import Path

from incapability.diagrams.reaction_run import JudgeRun, RunReaction
from incapability.models.scenario import LoadScenario

CORPUS = Path(__file__).resolve().parents[1] / "tests" / "robots"
DEFAULT = ["pedestal_arm", "mimic_fingers", "weak_shoulder"]


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument(
        "--robot",
        nargs="+",
        default=[str(CORPUS / f"{name}.yaml") for name in DEFAULT],
        help="robot descriptions (YAML files or built-in names)",
    )
    parser.add_argument("--task", default="lift")
    args = parser.parse_args()
    print(
        "| robot | task | verdict | stuck at s | drift mm (≤ 5) | slip mm | "
        "object moved mm | wall s |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for robot in args.robot:
        start = time.perf_counter()
        run = RunReaction(LoadScenario(args.task, robot=robot))
        wall = time.perf_counter() - start
        outcome = JudgeRun(run).outcome.name.lower()
        drift, slip = run.max_ee_drift_attempt(), run.max_slip_attempt()
        moved = run.max_object_displacement(attempts_only=True)
        print(
            f"| {Path(robot).stem} | {args.task} | {outcome} | "
            f"{run.detection_time} | "
            f"{'–' if drift is None else f'{1000 * drift:.2f}'} | "
            f"{'–' if slip is None else f'{1000 * slip:.2f}'} | "
            f"{1000 * moved:.2f} | {wall:.1f} |",
            flush=True,
        )


if __name__ == "__main__":
    main()
