"""What fewer ξ_0 seeds would cost the plans, and what they would save.

``AttemptOptions.num_seeds`` is how many IK seeds give ξ_0 candidates (4
by default, plus the supplied configuration). Fewer candidates plan
faster (issues 19 and 23's speed targets) but may miss the best one.
Per generated bench task (a folder from ``incapability bench generate``,
or ``--n`` tasks generated here) this plans each task's attempt with the
bench's own options (``AttemptOptionsFor``: an open-hand push holds its
hand's turn) once per seed count, alternated task by task in one process,
and prints per seed count:

- plans that succeed, and whose goal the computational observer ranks
  first (the bench's ``observer top-1``);
- the whole call's wall time, median, and the median of its ratio to the
  first seed count's on the same task (10th–90th percentile);
- plans whose knots are the first seed count's (to 1e-9), and plans whose
  objective is worse (by more than 1e-6), with the largest relative
  worsening, in all and per family.

    python benchmarks/seed_count.py --bench /tmp/bench --step 3 --seeds 4 2
"""

import argparse
import collections
import dataclasses as dc
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from incapability.diagrams.bench.generate import GenerateBench, LoadManifest
from incapability.diagrams.bench.jobs import InferGoal, ObserverCandidates
from incapability.diagrams.cli.options import Bounded
from incapability.diagrams.planning import MakeAttemptProblem
from incapability.diagrams.reaction import AttemptOptionsFor, ReactionOptions
from incapability.models.scenario import LoadScenario
from incapability.systems.attempt_optimization import PlanAttempt

# Knots closer than this are the same plan, rad or m.
SAME = 1e-9
# An objective larger than the reference's by more than this is worse.
WORSE = 1e-6


@dc.dataclass(frozen=True)
class Plan:
    success: bool
    seconds: float
    objective: float
    top1: bool
    knots: np.ndarray


def PlanTask(folder: Path, task, seeds) -> dict[int, Plan]:
    """The task's plan per seed count, in the order given."""
    scenario = LoadScenario(str(folder / task.task))
    base = AttemptOptionsFor(scenario, ReactionOptions())
    problem = MakeAttemptProblem(scenario)
    candidates = ObserverCandidates("", scenario.attempt, scenario.displacement)
    plans = {}
    for n in seeds:
        start = time.perf_counter()
        result = PlanAttempt(problem, dc.replace(base, num_seeds=n))
        seconds = time.perf_counter() - start
        top1 = bool(
            result.success
            and InferGoal(result.displacements, candidates).ranks[0] == 1
        )
        plans[n] = Plan(
            success=bool(result.success),
            seconds=seconds,
            objective=float(result.objective) if result.success else np.nan,
            top1=top1,
            knots=np.asarray(result.knots),
        )
    return plans


def _Same(a: Plan, b: Plan) -> bool:
    return (
        a.knots.shape == b.knots.shape
        and a.knots.size > 0
        and float(np.max(np.abs(a.knots - b.knots))) <= SAME
    )


def Compare(plans, n: int, ref: int) -> tuple[int, list[float]]:
    """Of tasks' plans ({seed count: Plan} each) that succeed with both
    counts: how many have the same knots with n seeds as with ref, and the
    relative worsening of each objective that is worse."""
    both = [p for p in plans if p[n].success and p[ref].success]
    worse = [
        (p[n].objective - p[ref].objective) / abs(p[ref].objective)
        for p in both
        if p[n].objective > p[ref].objective + WORSE
    ]
    return sum(_Same(p[n], p[ref]) for p in both), worse


def PrintTables(rows, seeds):
    """rows: [(family, {seed count: Plan})]."""
    ref = seeds[0]
    print(
        "| num_seeds | plans | success | observer top-1 | median ms | "
        f"time / {ref} seeds: median (p10–p90) | same knots | objective "
        "worse | largest worsening |"
    )
    print("|---|---|---|---|---|---|---|---|---|")
    for n in seeds:
        plans = [p[n] for _, p in rows]
        ratio = np.array([p[n].seconds / p[ref].seconds for _, p in rows])
        same, worse = Compare([p for _, p in rows], n, ref)
        print(
            f"| {n} | {len(plans)} | {sum(p.success for p in plans)} | "
            f"{sum(p.top1 for p in plans)} | "
            f"{1000 * np.median([p.seconds for p in plans]):.0f} | "
            f"{np.median(ratio):.2f} ({np.percentile(ratio, 10):.2f}–"
            f"{np.percentile(ratio, 90):.2f}) | {same} | {len(worse)} | "
            f"{max(worse, default=0.0):.1%} |"
        )
    families = collections.defaultdict(list)
    for family, p in rows:
        families[family].append(p)
    for n in seeds[1:]:
        print(f"\nPer family, {n} seeds against {ref}:")
        print("| family | plans | same knots | objective worse | largest |")
        print("|---|---|---|---|---|")
        for family, plans in sorted(families.items()):
            same, worse = Compare(plans, n, ref)
            print(
                f"| {family} | {len(plans)} | {same} | {len(worse)} | "
                f"{max(worse, default=0.0):.1%} |"
            )


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument(
        "--bench",
        type=Path,
        help="a bench folder (default: --n tasks generated here)",
    )
    parser.add_argument("--n", type=Bounded(int, 1, 10000), default=20)
    parser.add_argument("--seed", type=Bounded(int, 0, 2**32 - 1), default=0)
    parser.add_argument(
        "--step",
        type=Bounded(int, 1, 10000),
        default=1,
        help="every step-th reachable generated task",
    )
    parser.add_argument(
        "--seeds",
        type=Bounded(int, 1, 64),
        nargs="+",
        default=[4, 2],
        help="seed counts; the first is the reference",
    )
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="seed_count_") as tmp:
        folder = args.bench
        if folder is None:
            folder = Path(tmp) / "bench"
            GenerateBench(n=args.n, seed=args.seed, out=folder, builtin=False)
        manifest = LoadManifest(folder)
        tasks = [
            t for t in manifest.tasks if t.reachable and t.family != "builtin"
        ][:: args.step]
        rows = []
        for i, task in enumerate(tasks, start=1):
            rows.append((task.family, PlanTask(folder, task, args.seeds)))
            print(f"[{i}/{len(tasks)}] {task.task_id}", file=sys.stderr)
        print(
            f"{len(tasks)} generated tasks of {folder} (reachable ones, "
            f"step {args.step}); seed counts {args.seeds}, alternated task "
            "by task"
        )
        PrintTables(rows, args.seeds)


if __name__ == "__main__":
    main()
