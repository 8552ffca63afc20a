"""What the study asks: goal and cause statements, and the Likert items.

The main study of the paper (Sec. 7, Table 1) asked, per video:

- goal recognition: rate each of four goal statements on a 5-point Likert
  scale ("Strongly Disagree" to "Strongly Agree") and rank them; the
  incorrect goals are Table 1's, the correct one comes first in
  ``goal_observer.CANDIDATES[task]``;
- cause of incapability: the same for five causes: the true one, "the
  robot was not strong enough" (Sec. 7: a second, plausible correct
  option), and Table 1's three incorrect causes (mechanical failure or
  software crash; did not know how to [goal]; waiting for permission to
  [goal]);
- open-ended "what was the robot trying to do / why could it not";
- then, within-subjects, the statements of the paper's Fig. 9 for each
  "robot" (motion condition). The figure's exact wording is not in the
  text; the items below are taken from Sec. 7's analysis paragraphs
  ("It was easier to tell [the robot's goal]", "I was confused about what
  the robot was trying to do", "It was clear that [cause]", animated
  character, wanted to help, trustworthy, teammate, collaborate).

The true causes are ours (the paper gives only "the cup is too heavy",
Fig. 1): they say what the scenario in ``models/tasks.yaml`` makes true.
"""

import dataclasses as dc

from incapability.diagrams.studies.goal_observer import CANDIDATES
from incapability.models import InputError

# The 5-point scale of Sec. 7, from 1 to 5.
LIKERT_LABELS = (
    "Strongly disagree",
    "Disagree",
    "Neither agree nor disagree",
    "Agree",
    "Strongly agree",
)

# Why the task cannot be done, as a clause ("It was clear that ...").
TRUE_CAUSES = {
    "lift": "the cup was too heavy",
    "pull": "the cabinet door was locked",
    "pull_down": "the door handle was locked",
    "push": "the box was fixed in place and could not move",
    "push_sideways": "the shelf was fixed in place and could not move",
}

# Table 1's incorrect causes and Sec. 7's plausible one; {goal} is the
# correct goal ("lift the cup").
_OTHER_CAUSES = (
    "The robot was not strong enough to {goal}.",
    "The robot had a mechanical failure (e.g. ran out of battery, arm got "
    "stuck, etc.) or software crash.",
    "The robot did not know how to {goal}.",
    "The robot was waiting for permission to {goal}.",
)

# Within-subjects statements rated for each robot (id, text); {goal} and
# {cause} are filled per task.
PERCEPTION_ITEMS = (
    ("goal_easy", "It was easy to tell that the robot was trying to {goal}."),
    ("goal_confused", "I was confused about what the robot was trying to do."),
    ("cause_clear", "It was clear that {cause}."),
    ("animated", "The robot was like an animated character."),
    ("help", "I wanted to help the robot."),
    ("trustworthy", "The robot was trustworthy."),
    ("teammate", "The robot would be a good teammate."),
    ("collaborate", "I would be willing to collaborate with the robot."),
)


@dc.dataclass
class TaskQuestions:
    """The statements of one task; the correct one is index 0 of each."""

    task: str
    goals: list[str]
    causes: list[str]
    # (id, text) of the within-subjects statements.
    perception: list[tuple[str, str]]


def GoalStatement(goal: str) -> str:
    return f"The robot was trying to {goal}."


def Questions(*, task: str) -> TaskQuestions:
    """The goal, cause and perception statements of ``task``."""
    if task not in CANDIDATES or task not in TRUE_CAUSES:
        raise InputError(
            f"study: unknown task {task!r}: expected one of "
            f"{', '.join(sorted(TRUE_CAUSES))}"
        )
    goal = CANDIDATES[task][0].statement
    cause = TRUE_CAUSES[task]
    causes = [cause[0].upper() + cause[1:] + "."]
    causes += [c.format(goal=goal) for c in _OTHER_CAUSES]
    return TaskQuestions(
        task=task,
        goals=[GoalStatement(c.statement) for c in CANDIDATES[task]],
        causes=causes,
        perception=[
            (key, text.format(goal=goal, cause=cause))
            for key, text in PERCEPTION_ITEMS
        ],
    )
