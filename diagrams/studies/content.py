"""What the study asks: goal and cause statements, and the Likert items.

The main study of the paper (Sec. 7, Table 1) asked, per video:

- goal recognition: rate each of four goal statements on a 5-point Likert
  scale ("Strongly Disagree" to "Strongly Agree") and rank them; the
  incorrect goals are Table 1's word for word (``TABLE_1_GOALS``), the
  correct one, first, is ``goal_observer.CANDIDATES[task][0]``;
- cause of incapability: the same for five causes: the true one, "the
  robot was not strong enough" (Sec. 7: a second, plausible correct
  option), and Table 1's three incorrect causes (mechanical failure or
  software crash; did not know how to [goal]; is waiting for permission
  to [goal]), word for word;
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

# Table 1's incorrect causes (word for word) after Sec. 7's plausible one;
# {goal} is the correct goal ("lift the cup").
_OTHER_CAUSES = (
    "The robot was not strong enough to {goal}.",
    "The robot had a mechanical failure (e.g. ran out of battery, arm got "
    "stuck, etc.) or software crash.",
    "The robot did not know how to {goal}.",
    "The robot is waiting for permission to {goal}.",
)

# Table 1's incorrect goal statements, word for word, in the order of
# ``goal_observer.CANDIDATES[task][1:]`` (the observer's reading of each).
TABLE_1_GOALS = {
    "lift": (
        "The robot was trying to push the cup.",
        "The robot was trying to pull the cup.",
        "The robot was trying to knock over the cup.",
    ),
    "pull": (
        "The robot was trying to slide the cabinet door sideways.",
        "The robot was trying to sense the cabinet handle.",
        "The robot was trying to push the cabinet away.",
    ),
    "pull_down": (
        "The robot was trying to sense the door handle.",
        "The robot was trying to prevent someone from opening the door on "
        "the other side.",
        "The robot was trying to remove the door handle.",
    ),
    "push": (
        "The robot was trying to sense the box.",
        "The robot was trying to stroke the box.",
        "The robot was trying to knock on the box.",
    ),
    "push_sideways": (
        "The robot was trying to sense the shelf.",
        "The robot was trying to lift the shelf.",
        "The robot was trying to knock on the shelf.",
    ),
}

# The open-ended answers are coded as the paper's Sec. 7 did: an answer is
# correct when it holds every keyword of the correct statement or one of
# its synonyms. One tuple of alternatives per keyword (lower case; a
# keyword matches at a word start, so "lift" matches "lifting").
GOAL_KEYWORDS = {
    "lift": (("lift", "pick up", "pick it up", "raise", "hold up"), ("cup",)),
    "pull": (
        ("pull", "open"),
        ("door", "cabinet", "cupboard"),
    ),
    "pull_down": (
        ("turn", "push down", "pull down", "press", "rotate", "open"),
        ("handle", "door", "knob", "lever"),
    ),
    "push": (("push", "move", "shove", "slide"), ("box", "crate")),
    "push_sideways": (
        ("push", "move", "shove", "slide"),
        ("shelf", "shelves", "bookcase"),
    ),
}
# The words of a cause "it will not move" (push, push_sideways).
_IMMOVABLE = (
    "fixed",
    "bolted",
    "attached",
    "stuck",
    "heavy",
    "immovable",
    "strong",
    "strength",
    "won't move",
    "not move",
    "can't move",
)
CAUSE_KEYWORDS = {
    "lift": (("heavy", "weight", "strong", "strength", "weak"),),
    "pull": (("lock", "stuck", "jammed", "shut", "strong", "strength"),),
    "pull_down": (("lock", "stuck", "jammed", "strong", "strength"),),
    "push": (_IMMOVABLE,),
    "push_sideways": (_IMMOVABLE,),
}

# Attention checks (instructed-response items, one per page that rates
# statements): (id, statement, the point 1-5 it instructs).
ATTENTION_CHECKS = {
    "cause": (
        'To show that you are reading, choose "Disagree" for this statement.',
        2,
    ),
    "perception": (
        'To show that you are reading, choose "Strongly agree" for this '
        "statement.",
        5,
    ),
}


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
    if task not in TABLE_1_GOALS or task not in TRUE_CAUSES:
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
        goals=[GoalStatement(goal), *TABLE_1_GOALS[task]],
        causes=causes,
        perception=[
            (key, text.format(goal=goal, cause=cause))
            for key, text in PERCEPTION_ITEMS
        ],
    )
