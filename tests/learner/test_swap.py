"""A clause that derives negatives gets its one-item swaps as candidates where they are more precise."""

import sys
from pathlib import Path

from hilp.learner.examples import build_tasks
from hilp.learner.target import Settings, TaskLearner

sys.path.insert(0, str(Path(__file__).resolve().parent))
from synthetic import nav_clause as clause  # noqa: E402


def test_a_clause_at_max_body_reaches_the_right_one_by_a_swap(nav):
    task = build_tasks(nav.generate(600, seed=3), nav.sig)[0]
    learner = TaskLearner(task, nav.sig, Settings(seed=0))
    wrong = learner.refiner.canonical(clause("connect(X,Y)", "is_red(X)", "visited_red"))  # four items: max_body
    right = learner.refiner.canonical(clause("connect(X,Y)", "is_yellow(Y)", "visited_red"))
    assert all("is_yellow" not in str(r) for r in learner.refiner.refine(wrong))  # at max_body: no literal can be added
    assert str(right) not in learner.pool
    derived = learner.coverage_of([wrong])[0]
    assert (learner.examples.labels()[derived] == 0).any()  # it derives negatives
    assert learner.swap([wrong]) > 0
    assert str(right) in learner.pool
    assert str(wrong) not in learner.pool  # swaps only: the clause itself is not added
    before = len(learner.pool)
    assert learner.swap([wrong]) == 0 and len(learner.pool) == before  # its swaps are weighed once
