"""The paper's Section 4 contrasts, under full and fixed-base kinematics.

``mut.Contrasts`` judges each contrast (README, "Reproducing Section 4",
shows the table with the reasons of those not reproduced); these tests
assert the ones reproduced from the rows' numbers, and check the
fixed-base rows against forward kinematics of a bare pydrake plant.
"""

import numpy as np
import pytest
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant

import incapability.diagrams.studies.comparison as mut
from incapability.diagrams.planning import MakeAttemptProblem
from incapability.models.scenario import LoadScenario
from incapability.systems.similarity import Distance


@pytest.fixture(scope="module")
def comparison():
    """The rows of lift and push, the results, the problems and the
    messages of ``progress``."""
    problems = {
        t: MakeAttemptProblem(LoadScenario(t)) for t in ("lift", "push")
    }
    messages = []
    rows, results = mut.RunComparison(problems, progress=messages.append)
    return rows, messages, results, problems


@pytest.fixture(scope="module")
def rows(comparison):
    """The full-kinematics rows by (task, cost, distance)."""
    return {
        (r.task, r.cost, r.distance): r
        for r in comparison[0]
        if r.kinematics == "full"
    }


@pytest.fixture(scope="module")
def fixed(comparison):
    """The fixed-base (paper) rows by (task, cost, distance)."""
    return {
        (r.task, r.cost, r.distance): r
        for r in comparison[0]
        if r.kinematics == "fixed_base"
    }


@pytest.fixture(scope="module")
def contrasts(comparison):
    rows, _, results, problems = comparison
    return {
        (c.claim, c.task, c.kinematics): c
        for c in mut.Contrasts(rows, results, problems)
    }


def test_progress_names_each_plan_in_order(comparison):
    rows, messages, _, _ = comparison
    cells = mut.ComparisonCells({"lift": None, "push": None})
    assert len(cells) == 2 * 2 * 3 * 3
    assert messages == [
        f"{t} {c} {d}" + ("" if k == "full" else f" ({k})")
        for k, t, c, d in cells
    ]
    assert [(r.kinematics, r.task, r.cost, r.distance) for r in rows] == cells


def test_every_combination_was_planned(rows, fixed):
    assert len(rows) == len(fixed) == 2 * 3 * 3
    # c_ee and c_b solve with every distance on both tasks.
    for task in ("lift", "push"):
        for cost in ("ee", "b"):
            for distance in ("proj", "dot", "l2"):
                assert rows[task, cost, distance].success


def test_c_ee_with_d_proj_is_aligned_on_both_tasks(rows, fixed):
    for table in (rows, fixed):
        for task in ("lift", "push"):
            assert table[task, "ee", "proj"].mean_alignment >= 0.9


def _Largest(row):
    return max(row.magnitude[b] for b in mut.BODY_POINTS)


@pytest.mark.parametrize("kinematics", mut.KINEMATICS)
def test_d_dot_over_exaggerates_on_push(kinematics, rows, fixed, contrasts):
    # The paper: d_dot over-exaggerates. On push it moves the body more and
    # less along x_d − x_f than d_proj, in both settings.
    table = rows if kinematics == "full" else fixed
    proj, dot = table["push", "ee", "proj"], table["push", "ee", "dot"]
    assert _Largest(dot) > 1.1 * _Largest(proj)
    assert dot.mean_alignment < proj.mean_alignment - 0.1
    verdict = contrasts["d_dot over-exaggerates", "push", kinematics]
    assert verdict.reproduced is True


def test_c_b_swings_sideways_on_push_with_full_kinematics(rows, contrasts):
    d = np.array([1.0, 0.0, 0.0])

    def Across(row):
        m = mut.MeanMotion(row)
        return np.linalg.norm(m - (m @ d) * d)

    b, ee = rows["push", "b", "proj"], rows["push", "ee", "proj"]
    assert Across(b) >= 0.05 and Across(b) >= 2 * Across(ee)
    assert contrasts["c_b swings sideways", "push", "full"].reproduced


@pytest.mark.parametrize("kinematics", mut.KINEMATICS)
def test_c_q_moves_the_elbow_down_on_lift(kinematics, rows, fixed, contrasts):
    # The paper: c_q on lift moves the elbow down instead of up; lift's
    # base is fixed, so both settings agree. With d_l2 it does not raise
    # it either.
    table = rows if kinematics == "full" else fixed
    assert table["lift", "ee", "proj"].motion["elbow"][2] > 0.05
    assert table["lift", "q", "proj"].motion["elbow"][2] < -0.05
    assert table["lift", "q", "l2"].motion["elbow"][2] < 0.01
    verdict = contrasts["c_q moves the elbow down", "lift", kinematics]
    assert verdict.reproduced is True


def test_every_contrast_has_a_verdict_and_each_no_a_reason(contrasts):
    claims = {c for c, _, _ in contrasts}
    assert claims == {
        "d_dot over-exaggerates",
        "d_l2 barely moves",
        "c_b swings sideways",
        "c_q moves the elbow down",
    }
    assert {k for _, _, k in contrasts} == set(mut.KINEMATICS)
    for c in contrasts.values():
        assert c.reproduced in (True, False), c
        assert c.measured
        assert bool(c.reason) == (not c.reproduced), c
    table = mut.ContrastsToMarkdown(list(contrasts.values()))
    assert "fixed base (paper)" in table
    assert table.count("\n") == len(contrasts) + 2


def _BarePlant(robot):
    """The robot alone, parsed by a bare pydrake Parser from its model
    file (none of the project's scene or kinematics code)."""
    fields = robot.LogFields()
    plant = MultibodyPlant(0.0)
    parser = Parser(plant)
    for xml in fields["package_xmls"]:
        parser.package_map().AddPackageXml(xml)
    parser.AddModels(fields["model_file"])
    plant.Finalize()
    return plant, fields


def _Points(plant, fields, context, q_robot, names):
    plant.SetPositions(context, q_robot)
    frames = {**fields["body_frames"], "ee": fields["ee_frame"]}
    return {
        b: plant.GetFrameByName(frames[b])
        .CalcPoseInWorld(context)
        .translation()
        .copy()
        for b in names
    }


@pytest.mark.parametrize("cost", ["ee", "b"])
@pytest.mark.parametrize("distance", ["proj", "dot", "l2"])
def test_fixed_base_rows_by_an_independent_forward_kinematics(
    cost, distance, comparison, fixed
):
    """On push (the base moves): the row's world motions are full FK of
    ξ_T − ξ_0, and the similarity term of the fixed-base attempt is the
    paper's footnote 3: the shoulder and elbow at ξ_T computed with the
    base where it was at ξ_0 (and for c_b, at q_d too)."""
    _, _, results, problems = comparison
    problem = problems["push"]
    result = results["push", cost, distance, "fixed_base"]
    assert result.success, result.status
    robot = problem.planning_scene.robot
    plant, fields = _BarePlant(robot)
    context = plant.CreateDefaultContext()
    big = problem.planning_scene.plant
    big_context = big.CreateDefaultContext()

    def Robot(q):
        big.SetPositions(big_context, q)
        return big.GetPositions(big_context, robot.instance)

    base = robot.base_positions
    xi_0, xi_T, q_d = result.xi_0, result.knots[-1], result.q_d

    def Held(q):
        q = q.copy()
        q[base] = xi_0[base]
        return q

    names = ["base", "shoulder", "elbow"]
    p0 = _Points(plant, fields, context, Robot(xi_0), names)
    pT = _Points(plant, fields, context, Robot(xi_T), names)
    row = fixed["push", cost, distance]
    for b in names:
        np.testing.assert_allclose(row.motion[b], pT[b] - p0[b], atol=1e-9)
    held_T = _Points(plant, fields, context, Robot(Held(xi_T)), names)
    held_d = _Points(plant, fields, context, Robot(Held(q_d)), names)
    full_d = _Points(plant, fields, context, Robot(q_d), names)
    points = ("base", "elbow", "shoulder") if cost == "ee" else names[1:]
    similarity = 0.0
    for b in points:
        moved = (pT if b == "base" else held_T)[b] - p0[b]
        if cost == "ee":
            target = problem.x_d - problem.target
        else:
            target = (full_d if b == "base" else held_d)[b] - p0[b]
        similarity += Distance(distance, moved, target)[0]
    assert result.terms["similarity"] == pytest.approx(similarity, abs=1e-9)
    # The setting matters here: the base moved, so holding it changes the
    # shoulder's position at ξ_T.
    assert np.linalg.norm(held_T["shoulder"] - pT["shoulder"]) > 0.05 or (
        np.linalg.norm(xi_T[base] - xi_0[base]) < 0.05
    )
    assert row.kinematics == "fixed_base"


def test_tables(rows):
    table = list(rows.values())
    csv = mut.RowsToCsv(table)
    assert csv.splitlines()[0].startswith(
        "task,kinematics,cost,distance,lam,alpha"
    )
    assert len(csv.splitlines()) == len(table) + 1
    md = mut.RowsToMarkdown(table)
    assert md.count("\n") == len(table) + 2
    assert np.isfinite(rows["push", "ee", "proj"].objective)


def test_compare_plans_the_kinematics_asked_for(tmp_path, capsys):
    """``--kinematics fixed-base`` plans the paper's setting only (9 rows
    for one task, not 18); ``--fixed-base-fk`` is not a compare option."""
    from incapability.diagrams.cli.main import main

    assert (
        main(
            [
                "compare",
                "--tasks",
                "lift",
                "--kinematics",
                "fixed-base",
                "--out",
                str(tmp_path),
            ]
        )
        == 0
    )
    lines = (tmp_path / "comparison.csv").read_text().splitlines()
    column = lines[0].split(",").index("kinematics")
    assert [line.split(",")[column] for line in lines[1:]] == ["fixed_base"] * 9
    md = (tmp_path / "comparison.md").read_text()
    assert "fixed base (paper) kinematics" in md and "full:" not in md
    with pytest.raises(SystemExit) as error:
        main(["compare", "--fixed-base-fk", "--out", str(tmp_path)])
    assert error.value.code == 2
    assert "--fixed-base-fk" in capsys.readouterr().err
