"""Who sees what: the participant id decides conditions and orders.

The rule, the same in Python (here) and in the page's JavaScript
(``questionnaire.js``, function ``assign``), so that tests and the analysis
can recompute what a participant saw:

- a participant id ``pid`` is 1 to 64 characters of ``[A-Za-z0-9_-]``; its
  number k is the id itself when it is a decimal integer below 2^31, else
  the 32-bit FNV-1a hash of its characters;
- one task per participant (``every_task`` false, the paper's design,
  Sec. 7: task and condition between-subjects): the task with index
  ``k mod n`` of the n tasks, in condition ``conditions[(k // n) mod C]``;
  over n·C consecutive ids every (task, condition) cell is filled once;
- every task (``every_task`` true): the task order is row ``k mod R`` of
  a Williams balanced Latin square of the n tasks (R = n rows for even n,
  2n for odd n), so that over R consecutive ids every task is in every
  position equally often and follows every other task equally often; the
  condition of the task with index i in the study's list is
  ``conditions[(k + i) mod C]``; over C consecutive ids every task is
  seen in every condition equally often;
- order of the statements shown for a question: a Fisher-Yates shuffle
  driven by mulberry32 seeded with FNV-1a of ``"{pid}|{task}|{question}"``.
"""

import dataclasses as dc
import re

from incapability.models import InputError

PID_PATTERN = re.compile(r"^[A-Za-z0-9_-]{1,64}$")
_MASK = 0xFFFFFFFF


def Fnv1a(text: str) -> int:
    """32-bit FNV-1a of the character codes of an ASCII string."""
    h = 0x811C9DC5
    for c in text:
        h ^= ord(c)
        h = (h * 0x01000193) & _MASK
    return h


def Mulberry32(seed: int):
    """The mulberry32 generator: yields floats in [0, 1), as the page's."""
    a = seed & _MASK
    while True:
        a = (a + 0x6D2B79F5) & _MASK
        t = _Imul(a ^ (a >> 15), 1 | a)
        t = ((t + _Imul(t ^ (t >> 7), 61 | t)) & _MASK) ^ t
        yield ((t ^ (t >> 14)) & _MASK) / 4294967296.0


def _Imul(a: int, b: int) -> int:
    """JavaScript's Math.imul, as an unsigned 32-bit result."""
    return (a * b) & _MASK


def Shuffle(*, n: int, seed: int) -> list[int]:
    """A permutation of range(n): Fisher-Yates with mulberry32(seed)."""
    order = list(range(n))
    rng = Mulberry32(seed)
    for i in range(n - 1, 0, -1):
        j = int(next(rng) * (i + 1))
        order[i], order[j] = order[j], order[i]
    return order


def WilliamsSquare(n: int) -> list[list[int]]:
    """A Williams balanced Latin square of n treatments (n or 2n rows)."""
    first, low, high = [0], 1, n - 1
    while len(first) < n:
        first.append(low)
        low += 1
        if len(first) < n:
            first.append(high)
            high -= 1
    rows = [[(v + r) % n for v in first] for r in range(n)]
    if n % 2 == 1 and n > 1:
        rows += [row[::-1] for row in rows]
    return rows


def CheckPid(pid: str) -> str:
    if not isinstance(pid, str) or not PID_PATTERN.match(pid):
        raise InputError(
            f"participant id {pid!r}: expected 1 to 64 characters of "
            "letters, digits, '_' or '-'"
        )
    return pid


def PidNumber(pid: str) -> int:
    """The number k of an id (see module doc)."""
    CheckPid(pid)
    if pid.isdigit() and int(pid) < 2**31:
        return int(pid)
    return Fnv1a(pid)


@dc.dataclass
class Block:
    """One task as one participant sees it."""

    task: str
    # The condition of the video the goal and cause questions are about.
    condition: str
    # Statement indices (0 = correct) in the order shown.
    goal_order: list[int]
    cause_order: list[int]
    # The robots (conditions) rated in the perception part, in order: the
    # one seen first, then the others.
    rated_conditions: list[str]


@dc.dataclass
class Assignment:
    pid: str
    blocks: list[Block]


def Assign(
    *,
    pid: str,
    tasks: list[str],
    conditions: list[str],
    num_goals: dict[str, int],
    num_causes: dict[str, int],
    every_task: bool = False,
) -> Assignment:
    """What participant ``pid`` sees (the rule of the module doc)."""
    k = PidNumber(pid)
    n, c = len(tasks), len(conditions)
    if every_task:
        square = WilliamsSquare(n)
        shown = [(i, conditions[(k + i) % c]) for i in square[k % len(square)]]
    else:
        shown = [(k % n, conditions[(k // n) % c])]
    blocks = []
    for i, condition in shown:
        task = tasks[i]
        blocks.append(
            Block(
                task=task,
                condition=condition,
                goal_order=Shuffle(
                    n=num_goals[task], seed=Fnv1a(f"{pid}|{task}|goal")
                ),
                cause_order=Shuffle(
                    n=num_causes[task], seed=Fnv1a(f"{pid}|{task}|cause")
                ),
                rated_conditions=[condition]
                + [c for c in conditions if c != condition],
            )
        )
    return Assignment(pid=pid, blocks=blocks)
