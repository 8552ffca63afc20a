"""Wall time of PlanAttempt with the paper's defaults, per task, against
another revision in the same run.

Prints, per robot and task, the median, 95th percentile and range over
repeated runs of the whole call (ξ_0 candidates, q_d, both stages) and of
the winning candidate's solve, beside the target (100 ms for a robot of
primitive collision shapes, 300 ms for one with mesh collision geometry:
issues 23 and 19). With ``--against REF`` (default ``main``) the same
calls are timed with ``systems/attempt_optimization.py`` as it is at git
revision REF, the two alternating run by run so that a busy machine slows
both alike, and the table gives the ratio of the medians (this / REF),
both objectives and the largest difference of their knots (0: the same
bits). Only that module and ``systems/similarity.py`` (its
costs) are taken from REF: the rest of the package (kinematics, scene)
is the working tree's.
``--refine-all`` adds the paper's selection (every candidate refined).
``--num-seeds N`` adds the same calls with N ξ_0 seeds instead of the
default's (timed in turn with the default, as the other variants): its
median, its ratio to the default's, its objective and the largest
difference of its knots from the default's (the trade issue 19 item 5
needs decided: fewer candidates plan faster but may miss the best one).
The paper reports about 0.5 s per solve with a fixed base and a few
seconds with a moving base.
"""

import argparse
import dataclasses as dc
import importlib.util
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from pydrake.geometry import Convex, Mesh, Role

import incapability.systems.attempt_optimization as this
from incapability.diagrams.cli.options import Bounded
from incapability.diagrams.planning import MakeAttemptProblem
from incapability.models.robot import BuiltinRobotNames
from incapability.models.scenario import BuiltinTaskNames, LoadScenario

# Targets of the whole call, ms (issue 23 item 2, issue 19 item 5).
TARGET_MS = {"primitives": 100.0, "meshes": 300.0}
# The PR2-like with every collision shape a convex OBJ (test corpus).
MESHED_FIXTURE = (
    Path(__file__).resolve().parents[1] / "tests" / "robots" / "meshed_pr2.yaml"
)


def _Import(revision: str, file: str, name: str, replace=()):
    """``file`` (a path in the repository) as it is at git ``revision``,
    with each (old, new) of ``replace`` substituted, imported as the
    module ``name``."""
    root = Path(__file__).resolve().parents[1]
    source = subprocess.run(
        ["git", "-C", str(root), "show", f"{revision}:{file}"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    for old, new in replace:
        source = source.replace(old, new)
    path = Path(tempfile.mkdtemp()) / f"{name}.py"
    path.write_text(source)
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


def ModuleAt(revision: str):
    """systems/attempt_optimization.py as it is at git ``revision``,
    imported as a module of its own, with that revision's
    systems/similarity.py (the costs it evaluates)."""
    _Import(revision, "systems/similarity.py", "similarity_ref")
    return _Import(
        revision,
        "systems/attempt_optimization.py",
        "attempt_optimization_ref",
        [
            (
                "from incapability.systems.similarity import",
                "from similarity_ref import",
            )
        ],
    )


def CollisionShapes(planning_scene) -> str:
    """ "meshes" if any robot collision geometry is a mesh or a convex
    hull, else "primitives"."""
    plant = planning_scene.plant
    inspector = planning_scene.scene_graph.model_inspector()
    robot = planning_scene.robot.instance
    for body in plant.GetBodyIndices(robot):
        frame = plant.GetBodyFrameIdIfExists(body)
        if frame is None:
            continue
        for g in inspector.GetGeometries(frame, Role.kProximity):
            if isinstance(inspector.GetShape(g), (Mesh, Convex)):
                return "meshes"
    return "primitives"


def _Time(module, problem, options):
    start = time.perf_counter()
    result = module.PlanAttempt(problem, options)
    elapsed = time.perf_counter() - start
    assert result.success, result.status
    return elapsed, result


def Measure(
    problem, runs: int, modules: dict, refine_all: bool, num_seeds=None
) -> dict:
    """{name: (whole-call times, single-solve times, last result)} per
    module (and per module + " all" with refine_all, + " seeds" with
    num_seeds), alternating."""
    variants = {}
    for name, module in modules.items():
        options = module.AttemptOptions()
        variants[name] = (module, options)
        if refine_all:
            variants[name + " all"] = (
                module,
                dc.replace(options, refine_all_candidates=True),
            )
    if num_seeds is not None:
        options = dc.replace(this.AttemptOptions(), num_seeds=num_seeds)
        variants["this seeds"] = (this, options)
    for module, options in variants.values():
        _Time(module, problem, options)  # Warm-up (first solver call).
    times = {name: ([], [], None) for name in variants}
    for run in range(runs):
        # Alternate the order, so neither variant always runs first.
        order = list(variants) if run % 2 == 0 else list(variants)[::-1]
        for name in order:
            module, options = variants[name]
            elapsed, result = _Time(module, problem, options)
            whole, single, _ = times[name]
            whole.append(elapsed)
            single.append(result.single_solve_time_s)
            times[name] = (whole, single, result)
    return {
        name: (np.array(w), np.array(s), r) for name, (w, s, r) in times.items()
    }


def _Cell(x):
    return (
        f"{1000 * np.median(x):.0f} {1000 * np.percentile(x, 95):.0f} "
        f"({1000 * x.min():.0f}–{1000 * x.max():.0f})"
    )


def _KnotDifference(a, b) -> str:
    """The largest difference of two results' knots ("0" if identical,
    "shape" if they differ in shape)."""
    if a.knots.shape != b.knots.shape:
        return "shape"
    if np.array_equal(a.knots, b.knots):
        return "0"
    return f"{np.max(np.abs(a.knots - b.knots)):.1e}"


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--runs", type=Bounded(int, 1, 10000), default=10)
    parser.add_argument("--tasks", nargs="+", default=BuiltinTaskNames())
    parser.add_argument(
        "--robot",
        nargs="+",
        default=[*BuiltinRobotNames(), str(MESHED_FIXTURE)],
        help="robots (built-in names or YAML files); default: every "
        "built-in and the meshed PR2-like of the test corpus",
    )
    parser.add_argument(
        "--against",
        default="main",
        metavar="REF",
        help="git revision whose attempt_optimization.py is timed in the "
        "same run (default main); 'none' times this tree only",
    )
    parser.add_argument(
        "--refine-all",
        action="store_true",
        help="also time the paper's selection (every candidate refined)",
    )
    parser.add_argument(
        "--num-seeds",
        type=Bounded(int, 1, 64),
        metavar="N",
        help="also time this tree with N ξ_0 seeds (1–64)",
    )
    args = parser.parse_args()
    modules = {"this": this}
    if args.against != "none":
        modules[args.against] = ModuleAt(args.against)
    options = this.AttemptOptions()
    print(
        f"PlanAttempt, defaults (T = {options.num_steps}, "
        f"{options.num_seeds} seeds + q_f, collision constraints on), "
        f"{args.runs} runs; ms: median p95 (min–max); load average "
        f"{os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs at the start\n"
    )
    names = list(modules)
    header = ["robot", "task", "base", "candidates", "whole call", "target"]
    if len(names) > 1:
        header += [f"whole call ({names[1]})", "ratio this / ref"]
    header += ["single solve"]
    if args.refine_all:
        header += ["refine all: whole call"]
    if args.num_seeds is not None:
        n = args.num_seeds
        header += [f"{n} seeds: whole call", f"ratio {n} seeds / defaults"]
    header += ["objective"]
    if args.num_seeds is not None:
        header += [f"objective ({n} seeds)", f"max |Δ knots| ({n} seeds)"]
    if len(names) > 1:
        header += [f"objective ({names[1]})", "max |Δ knots| (this − ref)"]
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    for robot in args.robot:
        for task in args.tasks:
            scenario = LoadScenario(task, robot=robot)
            problem = MakeAttemptProblem(scenario)
            m = Measure(
                problem, args.runs, modules, args.refine_all, args.num_seeds
            )
            whole, single, result = m["this"]
            target = TARGET_MS[CollisionShapes(problem.planning_scene)]
            met = "met" if 1000 * np.median(whole) <= target else "not met"
            cells = [
                problem.planning_scene.robot.config.name,
                task,
                "moves" if scenario.base_free else "fixed",
                str(result.seeds_tried),
                _Cell(whole),
                f"{target:.0f} ({met})",
            ]
            if len(names) > 1:
                ref = m[names[1]]
                cells += [
                    _Cell(ref[0]),
                    f"{np.median(whole) / np.median(ref[0]):.2f}",
                ]
            cells += [_Cell(single)]
            if args.refine_all:
                cells += [_Cell(m["this all"][0])]
            if args.num_seeds is not None:
                fewer = m["this seeds"]
                cells += [
                    _Cell(fewer[0]),
                    f"{np.median(fewer[0]) / np.median(whole):.2f}",
                ]
            cells += [f"{result.objective:.4f}"]
            if args.num_seeds is not None:
                cells += [
                    f"{fewer[2].objective:.4f}",
                    _KnotDifference(fewer[2], result),
                ]
            if len(names) > 1:
                cells += [
                    f"{m[names[1]][2].objective:.4f}",
                    _KnotDifference(result, m[names[1]][2]),
                ]
            print("| " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
