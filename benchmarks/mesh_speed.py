"""Wall time of PlanAttempt on the PR2-like and on the same robot with
mesh collision geometry (tests/robots/meshed_pr2.yaml: every collision
shape a convex OBJ), alternated run by run in one process so that a busy
machine slows both alike (issue 19 item 5). Prints, per task, the median
whole call of each robot, their ratio (meshes / primitives) and both
objectives; ``--restrict`` adds meshed_pr2 with
``AttemptOptions.restrict_collision_pairs`` (systems/collision_pairs.py)
and its ratio to meshed_pr2 without it."""

import argparse
import dataclasses as dc
import os
import time
from pathlib import Path

import numpy as np

import incapability.systems.attempt_optimization as ao
from incapability.diagrams.planning import MakeAttemptProblem
from incapability.models.scenario import BuiltinTaskNames, LoadScenario

MESHED = Path(__file__).resolve().parents[1] / "tests/robots/meshed_pr2.yaml"


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--tasks", nargs="+", default=BuiltinTaskNames())
    parser.add_argument("--restrict", action="store_true")
    args = parser.parse_args()
    print(
        f"PlanAttempt, defaults, {args.runs} runs, ms (median); load "
        f"average {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs\n"
    )
    header = ["task", "pr2_like", "meshed_pr2", "ratio meshes / primitives"]
    if args.restrict:
        header += ["meshed_pr2 restricted", "ratio restricted / all pairs"]
    header += ["objective pr2_like", "objective meshed_pr2"]
    if args.restrict:
        header += ["objective restricted"]
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    plain = ao.AttemptOptions()
    for task in args.tasks:
        meshed = MakeAttemptProblem(LoadScenario(task, robot=str(MESHED)))
        variants = {
            "pr2_like": (MakeAttemptProblem(LoadScenario(task)), plain),
            "meshed_pr2": (meshed, plain),
        }
        if args.restrict:
            variants["restricted"] = (
                meshed,
                dc.replace(plain, restrict_collision_pairs=True),
            )
        times = {name: [] for name in variants}
        objective = {}
        for problem, options in variants.values():
            ao.PlanAttempt(problem, options)  # Warm-up.
        for run in range(args.runs):
            order = list(variants) if run % 2 == 0 else list(variants)[::-1]
            for name in order:
                problem, options = variants[name]
                start = time.perf_counter()
                result = ao.PlanAttempt(problem, options)
                times[name].append(time.perf_counter() - start)
                assert result.success, result.status
                objective[name] = result.objective
        ms = {name: 1000 * np.median(t) for name, t in times.items()}
        cells = [
            task,
            f"{ms['pr2_like']:.0f}",
            f"{ms['meshed_pr2']:.0f}",
            f"{ms['meshed_pr2'] / ms['pr2_like']:.2f}",
        ]
        if args.restrict:
            cells += [
                f"{ms['restricted']:.0f}",
                f"{ms['restricted'] / ms['meshed_pr2']:.2f}",
            ]
        cells += [
            f"{objective['pr2_like']:.4f}",
            f"{objective['meshed_pr2']:.4f}",
        ]
        if args.restrict:
            cells += [f"{objective['restricted']:.4f}"]
        print("| " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
