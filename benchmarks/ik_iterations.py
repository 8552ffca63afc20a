"""At which SNOPT major iteration does each successful IK converge, would
a lower iteration cap change any IK result, and would a pre-check of the
ξ_0 seeds without the collision constraint drop a seed whose IK succeeds?

Every SolveIk call (systems/kinematics.py, cap IK_MAX_ITERATIONS) made
while generating bench tasks (``incapability bench generate``: IK at each
draw's approach point, x_f and x_d), setting up each task
(MakeAttemptProblem) and planning its attempt (PlanAttempt: the ξ_0
candidates and q_d) is solved as usual, and then again:
- if it succeeded, with the smallest cap that gives the same solution to
  the bit (bisection over 1 … the cap; below it SNOPT either stops short,
  or, at the cap itself, may report "accuracy not achieved" (info 3, a
  success for Drake) at another point);
- with ``--cap``, whether the result is the same: the same success and the
  same bits, or a failure again.

Prints, per call site, the histogram of those convergence iterations,
the largest, how many calls failed (and the wall time they took at the
current cap), and how many results a cap of ``--cap`` would change (0:
none of the calls measured).

With ``--relaxed``, each ξ_0 seed's IK in PlanAttempt is also solved
without the collision constraint (tool pose and joint limits alone): the
last table counts the seeds for which that stops locally infeasible
(kInfeasibleConstraints), which a pre-check would drop, how many of those
the full IK solves (a pre-check keeps every plan only if 0), and the
wall time of the dropped seeds' IK and of the pre-check solves.

    python benchmarks/ik_iterations.py --n 60 --cap 50 --relaxed
"""

import argparse
import collections
import dataclasses as dc
import os
import sys
import tempfile
import time

import numpy as np
from pydrake.solvers import SnoptSolver, SolverOptions

import incapability.systems.attempt_optimization as attempt_optimization
import incapability.systems.kinematics as kinematics
from incapability.diagrams.bench.generate import GenerateBench
from incapability.diagrams.planning import MakeAttemptProblem
from incapability.models.scenario import LoadScenario
from incapability.systems.attempt_optimization import PlanAttempt

_LIMIT = "Major iterations limit"
# The call sites, innermost first, by the function that called SolveIk.
_SITES = {
    "RelaxedIk": "ξ_0 seeds without collision (--relaxed)",
    "_GoalConfiguration": "q_d (PlanAttempt)",
    "_Candidates": "ξ_0 candidates (PlanAttempt)",
    "SolveTaskConfigurations": "task setup (q_f, q_d)",
    "MakeNominalTask": "nominal task (approach; bench generate's check)",
}
_BINS = [(1, 10), (11, 20), (21, 30), (31, 40), (41, 50), (51, 60)]
_BINS += [(61, 70), (71, 80), (81, 90), (91, 100)]


def _Site() -> str:
    frame = sys._getframe(2)
    while frame is not None:
        name = frame.f_code.co_name
        if name in _SITES:
            return _SITES[name]
        frame = frame.f_back
    return "other"


class RecordingSnopt:
    """SnoptSolver for SolveIk that also measures each solve (see the
    module docstring); the result it returns is the ordinary one."""

    def __init__(self, records: list, cap: int | None):
        self._solver = SnoptSolver()
        self._records = records
        self._cap = cap

    def available(self):
        return self._solver.available()

    def solver_id(self):
        return self._solver.solver_id()

    def _Solve(self, prog, limit):
        options = SolverOptions()
        options.SetOption(self._solver.solver_id(), _LIMIT, limit)
        return self._solver.Solve(prog, None, options)

    @staticmethod
    def _Same(a, b) -> bool:
        return a.is_success() == b.is_success() and (
            not a.is_success() or np.array_equal(a.get_x_val(), b.get_x_val())
        )

    def Solve(self, prog, initial_guess, options):
        given = options.options.get(self._solver.solver_id().name(), {})
        if initial_guess is not None or set(given) != {_LIMIT}:
            raise RuntimeError(f"unexpected SolveIk options {given}")
        limit = int(given[_LIMIT])
        start = time.perf_counter()
        result = self._solver.Solve(prog, None, options)
        seconds = time.perf_counter() - start
        converged = None
        if result.is_success():
            low, high = 1, limit
            while low < high:
                mid = (low + high) // 2
                if self._Same(self._Solve(prog, mid), result):
                    high = mid
                else:
                    low = mid + 1
            converged = low
        same_at_cap = None
        if self._cap is not None:
            same_at_cap = self._Same(self._Solve(prog, self._cap), result)
        self._records.append(
            dict(
                site=_Site(),
                success=result.is_success(),
                info=result.get_solver_details().info,
                converged=converged,
                seconds=seconds,
                same_at_cap=same_at_cap,
            )
        )
        return result


def RecordRelaxed(pairs: list, records: list):
    """Makes PlanAttempt's ξ_0 seed IK (the calls from _Candidates with a
    collision constraint) also solve its relaxed problem and record
    (relaxed infeasible?, its seconds, full success, full seconds); the
    seconds are those of the solves themselves (``records``' of
    RecordingSnopt), without the measurements' extra solves."""
    solve = attempt_optimization.SolveIk

    def Seconds(first: int) -> float:
        return sum(r["seconds"] for r in records[first:])

    def RelaxedIk(planning_scene, context, problem):
        return solve(
            planning_scene, context, dc.replace(problem, min_distance=None)
        )

    def Solve(planning_scene, context, problem):
        first = len(records)
        result = solve(planning_scene, context, problem)
        if problem.min_distance is None or _Site() != _SITES["_Candidates"]:
            return result
        full_s = Seconds(first)
        first = len(records)
        relaxed = RelaxedIk(planning_scene, context, problem)
        pairs.append(
            dict(
                infeasible=relaxed.status.startswith("kInfeasibleConstraints"),
                relaxed_s=Seconds(first),
                success=result.success,
                full_s=full_s,
            )
        )
        return result

    attempt_optimization.SolveIk = Solve


def _Histogram(iterations) -> str:
    counts = [sum(lo <= j <= hi for j in iterations) for lo, hi in _BINS]
    return " | ".join(str(c) for c in counts)


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument(
        "--robot",
        nargs="+",
        default=["pr2_like", "mobile_ur", "tests/robots/meshed_pr2.yaml"],
    )
    parser.add_argument(
        "--n", type=int, default=100, help="generated tasks per robot"
    )
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument(
        "--cap",
        type=int,
        default=None,
        help="also solve every IK at this cap and count changed results",
    )
    parser.add_argument(
        "--relaxed",
        action="store_true",
        help="count the ξ_0 seeds a collision-free pre-check would drop",
    )
    args = parser.parse_args()
    records, pairs = [], []
    if args.relaxed:
        RecordRelaxed(pairs, records)
    kinematics.SnoptSolver = lambda: RecordingSnopt(records, args.cap)
    print(
        f"SolveIk at cap {kinematics.IK_MAX_ITERATIONS}; {args.n} generated "
        f"tasks per robot (seed {args.seed}) and the built-in ones; load "
        f"average {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs at the "
        "start\n",
        flush=True,
    )
    plans = 0
    for robot in args.robot:
        with tempfile.TemporaryDirectory() as folder:
            manifest = GenerateBench(
                n=args.n, seed=args.seed, out=folder, robot=robot
            )
            for task in manifest.tasks:
                if not task.reachable:
                    continue
                name = task.task
                if task.seed:
                    name = os.path.join(folder, task.task)
                scenario = LoadScenario(
                    name, robot=None if task.seed else robot
                )
                PlanAttempt(MakeAttemptProblem(scenario))
                plans += 1
        print(f"{robot}: {len(records)} IK solves so far", flush=True)
    header = [
        "call site",
        "solves",
        "succeeded",
        *(f"{lo}–{hi}" for lo, hi in _BINS),
        "largest",
        "failed",
        "failed: s at the cap",
    ]
    if args.cap is not None:
        header.append(f"changed at cap {args.cap}")
    print(f"\n{plans} attempts planned\n")
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    by_site = collections.defaultdict(list)
    for r in records:
        by_site[r["site"]].append(r)
    by_site["all"] = records
    for site, rows in by_site.items():
        iterations = [r["converged"] for r in rows if r["success"]]
        failed = [r for r in rows if not r["success"]]
        cells = [
            site,
            str(len(rows)),
            str(len(iterations)),
            _Histogram(iterations),
            str(max(iterations, default=0)),
            str(len(failed)),
            f"{sum(r['seconds'] for r in failed):.1f}",
        ]
        if args.cap is not None:
            cells.append(str(sum(not r["same_at_cap"] for r in rows)))
        print("| " + " | ".join(cells) + " |")
    infos = collections.Counter(r["info"] for r in records if not r["success"])
    print(f"\nSNOPT info of the failures: {dict(sorted(infos.items()))}")
    if args.relaxed:
        dropped = [p for p in pairs if p["infeasible"]]
        print(
            "\n| ξ_0 seeds | relaxed IK infeasible (dropped) | of those, "
            "solved by the full IK | full IK s of the dropped | relaxed IK s "
            "(all) |"
        )
        print("|---|---|---|---|---|")
        print(
            f"| {len(pairs)} | {len(dropped)} | "
            f"{sum(p['success'] for p in dropped)} | "
            f"{sum(p['full_s'] for p in dropped):.1f} | "
            f"{sum(p['relaxed_s'] for p in pairs):.1f} |"
        )


if __name__ == "__main__":
    main()
