"""200 consecutive PlanAttempt calls in one process: memory and speed.

Prints, per block of calls, the median wall time of a call and the
process's peak resident memory (ru_maxrss) and traced Python memory after
the block. A leak shows as growth from block to block; a slowdown as rising
medians.
"""

import argparse
import resource
import time
import tracemalloc

import numpy as np

from incapability.diagrams.planning import MakeAttemptProblem
from incapability.models.scenario import LoadScenario
from incapability.systems.attempt_optimization import PlanAttempt


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--calls", type=int, default=200)
    parser.add_argument("--block", type=int, default=20)
    parser.add_argument("--task", default="lift")
    args = parser.parse_args()
    problem = MakeAttemptProblem(LoadScenario(args.task))
    PlanAttempt(problem)  # Warm-up.
    tracemalloc.start()
    print(f"{args.calls} PlanAttempt calls on {args.task}\n")
    print("| calls | median ms | max ms | peak RSS MB | traced Python MB |")
    print("|---|---|---|---|---|")
    times = []
    for i in range(1, args.calls + 1):
        start = time.perf_counter()
        result = PlanAttempt(problem)
        times.append(time.perf_counter() - start)
        assert result.success, result.status
        if i % args.block == 0:
            block = np.array(times[-args.block :])
            rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
            traced = tracemalloc.get_traced_memory()[0] / 1e6
            print(
                f"| {i - args.block + 1}–{i} | {1000 * np.median(block):.1f} "
                f"| {1000 * block.max():.1f} | {rss:.0f} | {traced:.2f} |"
            )


if __name__ == "__main__":
    main()
