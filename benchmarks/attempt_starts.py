"""Every Section 4 row planned twice: from the problem, and with
q_reference and the supplied ξ_0 moved by 1e-9 rad (issue 25).

The check of tests/test_attempt_starts.py on all 90 rows (both robots ×
five tasks × three costs × three distances; CI plans ten of them), as a
table (``--seed`` and ``--scale`` choose the perturbation): per row the
status of both plans, the largest distance of a body point between them
at any knot (mm; stable is ≤ 1 mm and the same status), both objectives
and the wall time of the first plan. The last line counts the stable
rows; the rows that moved before the candidates were rounded
(tests/test_attempt_starts.py's ONCE_UNSTABLE) are marked.
"""

import argparse
import dataclasses as dc
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from test_attempt_starts import (  # noqa: E402
    ONCE_UNSTABLE,
    AllRows,
    Compare,
    Perturbed,
)

from incapability.diagrams.planning import MakeAttemptProblem  # noqa: E402
from incapability.diagrams.studies.comparison import SECTION_4  # noqa: E402
from incapability.models.scenario import LoadScenario  # noqa: E402


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument(
        "--robot", nargs="+", help="only these robots (default: both)"
    )
    parser.add_argument(
        "--tasks", nargs="+", help="only these tasks (default: all five)"
    )
    parser.add_argument(
        "--seed",
        type=int,
        default=1,
        help="seed of the perturbation (default: 1, the test's)",
    )
    parser.add_argument(
        "--scale",
        type=float,
        default=1e-9,
        help="size of the perturbation, rad or m (default: 1e-9)",
    )
    args = parser.parse_args()
    rows = [
        r
        for r in AllRows()
        if (not args.robot or r[0] in args.robot)
        and (not args.tasks or r[1] in args.tasks)
    ]
    print(
        "| robot | task | cost | d | status | moved mm | objective | "
        "objective (moved) | time s | moved once |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    problems, stable = {}, 0
    for robot, task, cost, distance in rows:
        if (robot, task) not in problems:
            problem = MakeAttemptProblem(LoadScenario(task, robot=robot))
            problems[robot, task] = (
                problem,
                Perturbed(problem, scale=args.scale, seed=args.seed),
            )
        problem, moved = problems[robot, task]
        options = dc.replace(SECTION_4, cost=cost, distance=distance)
        start = time.perf_counter()
        a, b, worst = Compare(problem, moved, options)
        elapsed = (time.perf_counter() - start) / 2
        ok = a.status == b.status and (not a.success or worst <= 1e-3)
        stable += ok
        status = (
            a.status if a.status == b.status else f"{a.status} / {b.status}"
        )
        expected = (
            "yes" if (robot, task, cost, distance) in ONCE_UNSTABLE else ""
        )
        print(
            f"| {robot} | {task} | {cost} | {distance} | {status[:40]} | "
            f"{1000 * worst:.3g}{'' if ok else ' **moved**'} | "
            f"{a.objective:.5f} | {b.objective:.5f} | {elapsed:.2f} | "
            f"{expected} |",
            flush=True,
        )
    print(
        f"\n{stable} of {len(rows)} rows stable (≤ 1 mm, same status) under "
        f"a {args.scale:g} perturbation, seed {args.seed}"
    )


if __name__ == "__main__":
    main()
