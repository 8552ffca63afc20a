"""What holding an open-hand push's hand turn costs the planner.

Per push task (built-in names or scenario YAML paths, e.g. a bench
folder's tasks/table_box_0008.yaml) and per allowed turn of the hand
(rad; ``AttemptOptions.orientation_tolerance``, which the reaction sets
from ``push_orientation_tolerance`` for a push): the wall time of the
whole PlanAttempt call, median and range over ``--runs`` runs, the turns
alternated run by run in one process so that a busy machine slows them
alike, and the ratio of each median to the first turn's. The drift the
turn buys is ``benchmarks/push_drift.py``'s.

    python benchmarks/push_turn_speed.py --tasks push push_sideways \\
        --turns 0.1 0.01
"""

import argparse
import dataclasses as dc
import statistics
import time
from pathlib import Path

from incapability.diagrams.planning import MakeAttemptProblem
from incapability.models.scenario import LoadScenario
from incapability.systems.attempt_optimization import (
    AttemptOptions,
    PlanAttempt,
)


def Measure(problem, turns, runs) -> dict:
    """Wall times (s) per turn, and the last result per turn."""
    options = {
        turn: dc.replace(AttemptOptions(), orientation_tolerance=turn)
        for turn in turns
    }
    for turn in turns:  # Warm-up: the first call builds the contexts.
        PlanAttempt(problem, options[turn])
    times = {turn: [] for turn in turns}
    results = {}
    for _ in range(runs):
        for turn in turns:
            start = time.perf_counter()
            results[turn] = PlanAttempt(problem, options[turn])
            times[turn].append(time.perf_counter() - start)
    return {"times": times, "results": results}


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--tasks", nargs="+", default=["push", "push_sideways"])
    parser.add_argument("--turns", nargs="+", type=float, default=[0.1, 0.01])
    parser.add_argument("--runs", type=int, default=5)
    args = parser.parse_args()
    first = args.turns[0]
    header = ["task"]
    for turn in args.turns:
        header += [f"{turn:g} rad: ms (min–max)", "objective"]
    header += [f"{turn:g} / {first:g}" for turn in args.turns[1:]]
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    for task in args.tasks:
        problem = MakeAttemptProblem(LoadScenario(task))
        m = Measure(problem, args.turns, args.runs)
        median = {t: statistics.median(v) for t, v in m["times"].items()}
        cells = [Path(task).stem]
        for turn in args.turns:
            times, result = m["times"][turn], m["results"][turn]
            cells += [
                f"{1000 * median[turn]:.0f} "
                f"({1000 * min(times):.0f}–{1000 * max(times):.0f})",
                f"{result.objective:.4f}"
                if result.success
                else f"failed: {result.status}",
            ]
        cells += [f"{median[t] / median[first]:.2f}" for t in args.turns[1:]]
        print("| " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
