"""Does the lift grasp creep with repetitions? The hand's drift from x_f.

Per number of repetitions N (the default 3, and the reliability suite's
former long run: 10 repetitions then a hold to 60 s of simulated time), the
incapable lift reaction's hand distance from the measured x_f at the end of
each rewind (where the hand is back at x_f), its creep per repetition (that
distance at the end of the last rewind, less the one when the attempts
began, over N), the largest drift during the attempts and rewinds
(``max_ee_drift_attempt``; bound 10 mm), the object's largest motion then
(bound 5 mm), whether the phases end ``attempt_N, rewind_N, hold``, whether
every plan succeeded, and the wall time (median and spread over --runs).

The ten-repetition run is a known regression (issue 20's merge, d955a20:
the cup's rigid hydroelastic property): 1.2-1.4 mm per repetition instead of
0.3 mm with point contact, 12.4 mm over ten. The suite keeps it visible
with a strict xfail on the default three-repetition run
(tests/integration/test_robustness.py,
test_lift_grasp_creeps_under_a_millimetre_per_repetition).

    python benchmarks/repetition_drift.py --repetitions 3 10 --runs 1
"""

import argparse
import time

import numpy as np

from incapability.diagrams.reaction import ReactionOptions
from incapability.diagrams.reaction_run import RunReaction
from incapability.models.scenario import LoadScenario
from incapability.systems.task_sequencing import SequencerOptions


def Options(repetitions: int) -> ReactionOptions:
    """The default options for 3; more repetitions hold to 60 s."""
    if repetitions == 3:
        return ReactionOptions()
    return ReactionOptions(
        sequencer=SequencerOptions(repetitions=repetitions),
        settle_time=60.0,
        max_duration=60.0,
    )


def RewindEnds(run) -> list[float]:
    """The hand's distance from x_f at the end of each rewind, m."""
    distance = np.linalg.norm(run.ee_positions - run.x_f, axis=1)
    out = []
    for p in run.phases:
        if p.name.startswith("rewind_"):
            last = np.flatnonzero(run.times <= p.end)[-1]
            out.append(float(distance[last]))
    return out


def Creep(run) -> float:
    """Creep per repetition, m: the distance from x_f at the end of the
    last rewind, less the one when the first attempt began, over the
    number of rewinds."""
    distance = np.linalg.norm(run.ee_positions - run.x_f, axis=1)
    first = next(p for p in run.phases if p.name == "attempt_1")
    start = distance[np.flatnonzero(run.times >= first.start)[0]]
    ends = RewindEnds(run)
    return (ends[-1] - float(start)) / len(ends)


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--repetitions", type=int, nargs="+", default=[3, 10])
    parser.add_argument("--runs", type=int, default=1)
    args = parser.parse_args()
    scenario = LoadScenario("lift")
    print(
        "| N | at x_f after each rewind, mm | creep mm/rep | drift mm "
        "(bound 10) | object moved mm (bound 5) | phases end | plans ok | "
        "wall s median (spread) |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for n in args.repetitions:
        walls = []
        for _ in range(args.runs):
            start = time.perf_counter()
            run = RunReaction(scenario, options=Options(n))
            walls.append(time.perf_counter() - start)
        names = [p.name for p in run.phases]
        ends_ok = names[-3:] == [f"attempt_{n}", f"rewind_{n}", "hold"]
        reacting = run.reacting()
        objects = run.object_positions
        moved = np.linalg.norm(objects[reacting] - objects[0], axis=1).max()
        plans_ok = [p.repetition for p in run.plans] == list(
            range(1, n + 1)
        ) and all(p.success for p in run.plans)
        ends = " ".join(f"{1e3 * d:.2f}" for d in RewindEnds(run))
        print(
            f"| {n} | {ends} | {1e3 * Creep(run):.2f} | "
            f"{1e3 * run.max_ee_drift_attempt():.1f} | {1e3 * moved:.1f} | "
            f"{'yes' if ends_ok else ', '.join(names[-3:])} | "
            f"{'yes' if plans_ok else 'no'} | {np.median(walls):.1f} "
            f"({min(walls):.1f}-{max(walls):.1f}) |",
            flush=True,
        )


if __name__ == "__main__":
    main()
