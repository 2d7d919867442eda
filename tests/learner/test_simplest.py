"""The program's clauses as the simplest clauses one item away that derive the same examples
(``TaskLearner.simplest``): where the log cannot tell two clauses apart, the shorter text is
written; where held-out worlds can tell, the one they prefer stays."""

import sys
from dataclasses import replace
from pathlib import Path

from hilp.learner.examples import build_tasks
from hilp.learner.extract import Chosen
from hilp.learner.target import Settings, TaskLearner
from hilp.logic.terms import Clause

sys.path.insert(0, str(Path(__file__).resolve().parent))
from synthetic import nav_clause as clause  # noqa: E402


def yellow_from_elsewhere(t) -> bool:
    """A move to a yellow object it connects to from a place that is not red, after a red visit."""
    names = {str(a) for a in t.state}
    y, at = t.subgoal.args[0], next(a.args[0] for a in t.state if a.pred == "achieve_obj")
    return f"is_yellow({y})" in names and f"connect({at},{y})" in names and f"is_red({at})" not in names and "visited_red" in names


def learner_for(log, sig, held=None) -> TaskLearner:
    task = build_tasks(log, sig)[0]
    held_task = None if held is None else next(t for t in build_tasks(held, sig) if str(t.target) == str(task.target))
    return TaskLearner(task, sig, Settings(seed=0), held=held_task)


def chosen(learner: TaskLearner, c: Clause) -> Chosen:
    c = learner.refiner.canonical(c)
    learner.pool[str(c)] = c
    learner.coverage[str(c)] = learner.coverage_of([c])[0]
    return Chosen(c, 1.0, 0.0, 0.0, 0)


def test_a_clause_the_log_cannot_tell_from_a_shorter_one_is_written_as_the_shorter(nav):
    """Robot navigation at 20 % noise, seed 9: no move to yellow from elsewhere than a red place after a red
    visit, so ``is_red(X)`` and ``visited_red`` derive the same examples; the program says the
    one with fewer argument places. Grey's clause has no such twin and stays."""
    log = nav.generate(1000, seed=9, noise=0.2)
    assert not any(yellow_from_elsewhere(t) for t in log)
    learner = learner_for(log, nav.sig)
    red_place = chosen(learner, clause("connect(X,Y)", "is_red(X)", "is_yellow(Y)"))
    grey = chosen(learner, clause("connect(X,Y)", "is_grey(Y)"))
    program, swapped = learner.simplest([red_place, grey])
    assert swapped == 1
    assert [str(ch.clause) for ch in program] == [
        str(learner.refiner.canonical(clause("connect(X,Y)", "is_yellow(Y)", "visited_red"))),
        str(grey.clause),
    ]


def test_held_out_worlds_that_tell_the_two_apart_keep_the_one_they_prefer(nav):
    """The same training log; held out, moves to yellow from elsewhere after a red visit that all
    fail: there ``visited_red`` derives failures ``is_red(X)`` does not, so no swap."""
    log = nav.generate(1000, seed=9, noise=0.2)
    held = [replace(t, success=False, next_state=t.state) if yellow_from_elsewhere(t) else t for t in nav.generate(1000, seed=1)]
    assert sum(yellow_from_elsewhere(t) for t in held) >= 3
    learner = learner_for(log, nav.sig, held)
    red_place = chosen(learner, clause("connect(X,Y)", "is_red(X)", "is_yellow(Y)"))
    program, swapped = learner.simplest([red_place])
    assert swapped == 0 and str(program[0].clause) == str(red_place.clause)
    # where the held-out moves succeed, as the world has them, it is the other way round
    learner = learner_for(log, nav.sig, nav.generate(1000, seed=1))
    program, swapped = learner.simplest([chosen(learner, red_place.clause)])
    assert swapped == 1 and "visited_red" in str(program[0].clause)


def test_hilp_induce_counts_the_swap_and_writes_the_shorter_clause(tmp_path, cli, nav):
    """End to end on the same log: the summary says the swap, the rule file holds the reference's
    yellow clause."""
    from hilp.logic.transitions import write_log

    log, out = tmp_path / "nav.jsonl", tmp_path / "nav.lp"
    write_log(log, nav.generate(1000, seed=9, noise=0.2))
    rc, text, _ = cli("induce", str(log), "--signature", str(nav.sig.path), "-o", str(out), "--workers", "1", "--quiet")
    assert rc == 0
    assert "1 clause(s) swapped for a simpler one deriving the same" in text
    assert "achieve_obj(Y) :- cur_act(X,Y), connect(X,Y), is_yellow(Y), visited_red." in out.read_text()
    assert "is_red(X), is_yellow(Y)" not in out.read_text()
