"""Who sees what (diagrams/studies/assignment.py): the hash and generator
against published values, the Williams square's balance, and the
between-subjects cells filled once per run of ids."""

import collections
import itertools
import math

import pytest

import incapability.diagrams.studies.assignment as mut
from incapability.models import InputError


def test_fnv1a_of_the_published_test_vectors():
    # The FNV-1a 32-bit test vectors (Fowler, Noll, Vo).
    assert mut.Fnv1a("") == 0x811C9DC5
    assert mut.Fnv1a("a") == 0xE40C292C
    assert mut.Fnv1a("foobar") == 0xBF9CF968


def test_mulberry32_is_in_the_unit_interval_and_seeded():
    a = list(itertools.islice(mut.Mulberry32(1), 1000))
    assert all(0.0 <= x < 1.0 for x in a)
    assert a == list(itertools.islice(mut.Mulberry32(1), 1000))
    assert a[:5] != list(itertools.islice(mut.Mulberry32(2), 5))
    # Roughly uniform: the mean of 1000 draws is 0.5 ± 4 σ (σ = 0.0091).
    assert abs(sum(a) / len(a) - 0.5) < 0.037


def test_imul_wraps_as_javascripts():
    # Math.imul(0xffffffff, 5) is -5, i.e. 2^32 - 5 unsigned.
    assert mut._Imul(0xFFFFFFFF, 5) == 2**32 - 5


@pytest.mark.parametrize("n", [1, 2, 5, 7])
def test_shuffle_is_a_permutation_and_each_order_occurs(n):
    orders = collections.Counter(
        tuple(mut.Shuffle(n=n, seed=s)) for s in range(2000)
    )
    for order in orders:
        assert sorted(order) == list(range(n))
    # 2000 draws see all n! ≤ 120 orders (a missing one has odds
    # 120 · (1 - 1/120)^2000 ≈ 7e-6 for n = 5).
    if n <= 5:
        assert len(orders) == math.factorial(n)


@pytest.mark.parametrize("n", [2, 3, 4, 5, 6])
def test_williams_square_is_balanced(n):
    rows = mut.WilliamsSquare(n)
    assert len(rows) == (n if n % 2 == 0 else 2 * n)
    for row in rows:
        assert sorted(row) == list(range(n))
    # Every treatment in every position equally often ...
    for position in range(n):
        counts = collections.Counter(row[position] for row in rows)
        assert set(counts.values()) == {len(rows) // n}
    # ... and every ordered pair adjacent equally often.
    pairs = collections.Counter(
        (a, b) for row in rows for a, b in itertools.pairwise(row)
    )
    assert len(pairs) == n * (n - 1)
    assert set(pairs.values()) == {len(rows) * (n - 1) // (n * (n - 1))}


@pytest.mark.parametrize(
    "pid, k", [("0", 0), ("17", 17), ("2147483648", mut.Fnv1a("2147483648"))]
)
def test_pid_number(pid, k):
    assert mut.PidNumber(pid) == k
    assert mut.PidNumber("p-1") == mut.Fnv1a("p-1")


@pytest.mark.parametrize("pid", ["", "a b", "é", "x" * 65, "../x", 3])
def test_a_bad_pid_is_refused(pid):
    with pytest.raises(InputError, match="participant id"):
        mut.CheckPid(pid)


TASKS = ["lift", "push", "pull"]
CONDITIONS = ["expressive", "repeated-failure"]
GOALS = {t: 4 for t in TASKS}
CAUSES = {t: 5 for t in TASKS}


def _Assign(pid, every_task=False):
    return mut.Assign(
        pid=pid,
        tasks=TASKS,
        conditions=CONDITIONS,
        num_goals=GOALS,
        num_causes=CAUSES,
        every_task=every_task,
    )


def test_consecutive_ids_fill_every_cell_once():
    start = 12  # any multiple of n·C = 6
    cells = [
        (b.task, b.condition)
        for pid in range(start, start + 6)
        for b in _Assign(str(pid)).blocks
    ]
    assert sorted(cells) == sorted(itertools.product(TASKS, CONDITIONS))


def test_a_block_shows_shuffled_statements_and_rates_its_condition_first():
    (block,) = _Assign("4").blocks
    assert block == _Assign("4").blocks[0]
    assert sorted(block.goal_order) == list(range(4))
    assert sorted(block.cause_order) == list(range(5))
    assert block.rated_conditions[0] == block.condition
    assert sorted(block.rated_conditions) == sorted(CONDITIONS)


def test_every_task_follows_the_square_and_balances_conditions():
    square = mut.WilliamsSquare(len(TASKS))
    seen = collections.Counter()
    for k in range(len(square)):
        blocks = _Assign(str(k), every_task=True).blocks
        assert [TASKS.index(b.task) for b in blocks] == square[k]
        seen.update((b.task, b.condition) for b in blocks)
    # 2n = 6 ids: each task 6 times, 3 in each condition.
    assert set(seen.values()) == {3}
