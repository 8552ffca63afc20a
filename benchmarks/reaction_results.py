"""The results of the reaction runs a speed-up must not change: per task,
robot and variant, the phases, the detection time, the final hand position
and every plan's knots. ``--save FILE`` records them; ``--compare FILE``
runs again and prints a table of the differences against the recorded
ones, with the tolerances of issue 23 (detection ±1 ms, hand ±0.5 mm,
phase boundaries ±1 ms, knots ±1e-6 rad); it exits 1 if any is exceeded.
"""

import argparse
import json
import sys
import time

import numpy as np

from incapability.diagrams.reaction_run import RunReaction
from incapability.models.robot import BuiltinRobotNames
from incapability.models.scenario import BuiltinTaskNames, LoadScenario

TOLERANCES = dict(phase=1e-3, detection=1e-3, hand=5e-4, knots=1e-6)


def Results(task: str, robot: str, capable: bool) -> dict:
    """The run's results as JSON-ready data."""
    start = time.perf_counter()
    run = RunReaction(LoadScenario(task, robot=robot), capable=capable)
    return dict(
        phases=[[p.name, p.start, p.end] for p in run.phases],
        detection_time=run.detection_time,
        final_hand=run.ee_positions[-1].tolist(),
        knots=[np.asarray(p.knots).tolist() for p in run.plans],
        transitions=[np.asarray(p.transition).tolist() for p in run.plans],
        sim_time=run.sim_time,
        wall_time=time.perf_counter() - start,
    )


def Differences(before: dict, after: dict) -> dict:
    """The largest difference of each result (inf: not comparable)."""
    names_b = [p[0] for p in before["phases"]]
    names_a = [p[0] for p in after["phases"]]
    phase = (
        max(
            abs(x - y)
            for pb, pa in zip(before["phases"], after["phases"], strict=False)
            for x, y in zip(pb[1:], pa[1:], strict=True)
        )
        if names_a == names_b
        else np.inf
    )
    db, da = before["detection_time"], after["detection_time"]
    detection = 0.0 if db is None and da is None else np.inf
    if db is not None and da is not None:
        detection = abs(db - da)
    hand = float(
        np.linalg.norm(np.subtract(before["final_hand"], after["final_hand"]))
    )
    knots = 0.0
    pairs = list(zip(before["knots"], after["knots"], strict=False))
    pairs += list(
        zip(before["transitions"], after["transitions"], strict=False)
    )
    if len(before["knots"]) != len(after["knots"]):
        knots = np.inf
    for kb, ka in pairs:
        kb, ka = np.asarray(kb), np.asarray(ka)
        if kb.shape != ka.shape:
            knots = np.inf
        elif kb.size:
            knots = max(knots, float(np.max(np.abs(kb - ka))))
    return dict(phase=phase, detection=detection, hand=hand, knots=knots)


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--tasks", nargs="+", default=BuiltinTaskNames())
    parser.add_argument("--robots", nargs="+", default=BuiltinRobotNames())
    parser.add_argument(
        "--variants", nargs="+", default=["incapable", "capable"]
    )
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--save", help="record the results in this JSON file")
    group.add_argument("--compare", help="compare with this JSON file")
    args = parser.parse_args()
    recorded = {}
    if args.compare:
        with open(args.compare) as f:
            recorded = json.load(f)
    results, failed = {}, False
    print(
        "| robot | task | variant | phases Δ ms | detection Δ ms "
        "| hand Δ mm | knots Δ | wall s before / after |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for robot in args.robots:
        for task in args.tasks:
            for variant in args.variants:
                key = f"{robot}/{task}/{variant}"
                results[key] = Results(task, robot, variant == "capable")
                if not args.compare:
                    print(f"{key}: {results[key]['wall_time']:.1f} s")
                    continue
                if key not in recorded:
                    print(f"| {robot} | {task} | {variant} | not recorded |")
                    failed = True
                    continue
                d = Differences(recorded[key], results[key])
                bad = [k for k, v in d.items() if not v <= TOLERANCES[k]]
                failed = failed or bool(bad)
                print(
                    f"| {robot} | {task} | {variant} "
                    f"| {1e3 * d['phase']:.3g} | {1e3 * d['detection']:.3g} "
                    f"| {1e3 * d['hand']:.3g} | {d['knots']:.2g} "
                    f"| {recorded[key]['wall_time']:.1f} / "
                    f"{results[key]['wall_time']:.1f} "
                    f"{'FAIL ' + ','.join(bad) if bad else ''}|"
                )
    if args.save:
        with open(args.save, "w") as f:
            json.dump(results, f)
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
