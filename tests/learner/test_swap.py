"""A clause that derives negatives gets its one-item swaps as candidates where they are more precise."""

from hilp.learner.examples import build_tasks
from hilp.learner.target import Settings, TaskLearner
from hilp.logic.asp import parse_atom
from hilp.logic.terms import Atom, Clause, Literal, Var

X, Y = Var("X"), Var("Y")


def clause(*body: str) -> Clause:
    """``achieve_obj(Y) :- cur_act(X,Y), <body>.`` with body atoms over X and Y."""
    atoms = [Atom("cur_act", (X, Y))]
    for text in body:
        a = parse_atom(text.replace("X", "x").replace("Y", "y"))
        atoms.append(Atom(a.pred, tuple({"x": X, "y": Y}.get(str(t), t) for t in a.args)))
    return Clause(Atom("achieve_obj", (Y,)), tuple(Literal(a) for a in atoms))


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
