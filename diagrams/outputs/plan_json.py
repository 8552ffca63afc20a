"""The plan of an attempt as JSON (``incapability plan --json``, the
benchmark's ``plans/<id>.json``; schema in the README)."""

from incapability.diagrams.outputs.io import FiniteOrNone
from incapability.models.scenario import Scenario
from incapability.systems.attempt_optimization import (
    AttemptOptions,
    AttemptProblem,
    AttemptResult,
)

# Version of the JSON written by `incapability plan`; see README.
PLAN_SCHEMA_VERSION = 2


def AttemptToJson(
    scenario: Scenario,
    problem: AttemptProblem,
    options: AttemptOptions,
    result: AttemptResult,
) -> dict:
    """The plan as a JSON-ready dict (schema in the README)."""
    return {
        "schema_version": PLAN_SCHEMA_VERSION,
        "task": scenario.name,
        **problem.planning_scene.robot.LogFields(),
        "knots": [[float(v) for v in q] for q in result.knots],
        "xi_0": None
        if result.xi_0 is None
        else [float(v) for v in result.xi_0],
        "q_d": None if result.q_d is None else [float(v) for v in result.q_d],
        "x_f": [float(v) for v in problem.target],
        "x_d": [float(v) for v in problem.x_d],
        "base_free": problem.base_free,
        "cost": options.cost,
        "distance": options.distance,
        "k": options.k,
        "lambda": options.lam,
        "alpha": options.alpha,
        "fixed_base_fk": options.fixed_base_fk,
        "objective": FiniteOrNone(result.objective),
        "terms": {k: FiniteOrNone(v) for k, v in result.terms.items()},
        "displacements": {
            b: [float(v) for v in d] for b, d in result.displacements.items()
        },
        "max_ee_drift": FiniteOrNone(result.max_ee_drift),
        "solver": result.solver,
        "solver_status": result.solver_status,
        "solve_time_s": result.solve_time_s,
        "single_solve_time_s": result.single_solve_time_s,
        "seeds_tried": result.seeds_tried,
        "seeds_succeeded": result.seeds_succeeded,
        "xi_0_source": result.xi_0_source,
        "seeds_stage1": result.seeds_stage1,
        "seeds_refined": result.seeds_refined,
        "max_body_motion": FiniteOrNone(result.max_body_motion),
        "weakness": result.weakness,
        "success": result.success,
        "status": result.status,
    }
