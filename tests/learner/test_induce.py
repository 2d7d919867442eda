"""Exact recovery of the rules that produced a log: room, robot navigation, a five-literal body,
the delete rule with `!=`, under noise; determinism; what a learned file looks like."""

import pytest

from hilp.learner.induce import Settings, induce, split
from hilp.logic.check import score
from hilp.logic.refinement import EFFECT, PRECONDITION, Refiner
from hilp.logic.rulefile import render
from hilp.logic.simulate import Simulator


def canonical_set(rules, sig):
    out = set()
    for part in (PRECONDITION, EFFECT):
        ref = Refiner(sig, part)
        out |= {f"{part}: {ref.canonical(c)}" for c in rules.part(part)}
    return out


def assert_recovers(domain, n, noise=0.0, seed=0):
    log = domain.generate(n, seed=seed, noise=noise)
    result = induce(log, domain.sig, Settings(seed=seed))
    assert canonical_set(result.rules, domain.sig) == canonical_set(domain.reference, domain.sig), render(result.rules)
    held_out = domain.generate(500, seed=seed + 1000)
    report = score(Simulator(result.rules, domain.sig), held_out)
    assert report.precondition_accuracy == 1.0 and report.next_state_accuracy == 1.0
    return result


def test_generators_agree_with_their_reference_rules(room, nav, chain, hold):
    for domain in (room, nav, chain, hold):
        report = score(Simulator(domain.reference, domain.sig), domain.generate(300, seed=5))
        assert (report.precondition_accuracy, report.next_state_accuracy) == (1.0, 1.0), domain.name


def test_recovers_room_rules_including_the_delete_rule_with_inequality(room):
    result = assert_recovers(room, 600)
    assert any("!=" in str(c) and c.head.pred == "del" for c in result.rules.effect)
    assert result.check.precondition_accuracy == 1.0 and result.check.next_state_accuracy == 1.0


def test_recovers_robot_navigation_rules_with_zero_arity_events(nav):
    result = assert_recovers(nav, 600)
    notes = {t.target: t.note for t in result.tasks}
    assert notes["del(visited_red/0)"].startswith("no positive example")


def test_recovers_a_five_literal_precondition(chain):
    result = assert_recovers(chain, 600)
    (rule,) = result.rules.precondition
    assert sum(1 for _ in rule.body_atoms()) == 5


@pytest.mark.parametrize("seed", [0, 1])
def test_recovers_room_rules_when_a_fifth_of_successes_are_logged_as_failures(room, seed):
    assert_recovers(room, 800, noise=0.2, seed=seed)


def test_same_log_and_seed_give_the_same_rule_file(room):
    log = room.generate(300, seed=3)
    a = render(induce(log, room.sig, Settings(seed=4)).rules)
    b = render(induce(log, room.sig, Settings(seed=4)).rules)
    assert a == b


def test_each_clause_is_commented_with_weight_and_coverage(room):
    result = induce(room.generate(300, seed=2), room.sig)
    for c in result.rules.precondition + result.rules.effect:
        assert c.comment.startswith("weight ") and "positives" in c.comment and "negatives" in c.comment


@pytest.mark.parametrize("name, noise, ablations", [("room", 0.2, ("bottom", "random")), ("nav", 0.0, ("greedy",))])
def test_the_trained_weights_choose_the_program(request, name, noise, ablations):
    # The same candidates, coverage and pruning; only what reads the final program differs. Without
    # the trained weights the rules are not the ones that produced the log. (A greedy cover of
    # room's candidates often is right; on robot navigation it takes the general `connect(X,Y)` first.)
    domain = request.getfixturevalue(name)
    log = domain.generate(500 if noise else 600, seed=4 if noise else 0, noise=noise)
    result = induce(log, domain.sig, Settings(seed=0), variants=ablations)
    assert canonical_set(result.rules, domain.sig) == canonical_set(domain.reference, domain.sig), render(result.rules)
    for choose in ablations:
        ablated = result.variants[choose].rules
        assert canonical_set(ablated, domain.sig) != canonical_set(domain.reference, domain.sig), (choose, render(ablated))


def test_a_chosen_clause_shows_the_trained_weight_never_zero(room):
    result = induce(room.generate(250, seed=6, noise=0.1), room.sig, Settings(seed=1))
    for c in result.rules.precondition + result.rules.effect:
        weight = float(c.comment.split(";")[0].split()[1])
        assert weight > 0.5, c.comment


def test_a_held_out_share_is_kept_out_of_training_and_scored(room):
    log = room.generate(400, seed=7)
    result = induce(log, room.sig, Settings(seed=2, holdout=0.2))
    assert result.held_out is not None and 0 < result.held_transitions < 150
    assert result.check.transitions + result.held_out.transitions == 400
    train, held = split(log, 0.2, 2)
    assert {t.episode for t in train}.isdisjoint({t.episode for t in held})  # whole episodes held out
    assert len(held) == result.held_transitions
    again = induce(log, room.sig, Settings(seed=2, holdout=0.2))
    assert render(again.rules) == render(result.rules) and again.held_transitions == result.held_transitions


def test_recovers_a_precondition_that_uses_one_event_twice(hold):
    # g(Y) :- cur_act(X,Y), p(Y,Z), e(Z), q(Y,T), e(T): q(Y,T) excludes nothing on its own
    result = assert_recovers(hold, 600)
    (rule,) = result.rules.precondition
    assert sum(1 for a in rule.body_atoms() if a.pred == "holds") == 2


def test_a_narrow_search_is_widened_until_the_log_is_explained_or_the_budget_is_spent(hold):
    from hilp.learner.candidates import SearchSettings
    from hilp.logic import limits

    log = hold.generate(600, seed=0)
    narrow = Settings(seed=0, search=SearchSettings(beam=1, keep=4), rounds=0)
    with limits.configured(search_clauses=0):
        spent = induce(log, hold.sig, narrow)
    assert spent.tasks[0].search.startswith("budget: the limit search_clauses=0 (raise it with --limit search_clauses=N)")
    assert spent.check.precondition_accuracy < 1.0
    widened = induce(log, hold.sig, narrow)
    assert widened.tasks[0].search == "explained"
    assert canonical_set(widened.rules, hold.sig) == canonical_set(hold.reference, hold.sig), render(widened.rules)


def test_coverage_grounded_by_two_workers_is_the_serial_coverage(room):
    from hilp.learner import coverage
    from hilp.learner.coverage import Examples, cover
    from hilp.learner.examples import build_tasks

    task = build_tasks(room.generate(900, seed=8), room.sig)[0]
    clauses = [Refiner(room.sig, PRECONDITION).canonical(c) for c in room.reference.precondition]
    serial, parallel = Examples(task), Examples(task)
    old, coverage.CHUNK = coverage.CHUNK, 100  # several chunks on a small log
    try:
        one = cover(serial, clauses, range(len(task)))
        two = cover(parallel, clauses, range(len(task)), workers=2)
    finally:
        coverage.CHUNK = old
    assert [a.tolist() for a in one] == [b.tolist() for b in two] and serial.label == parallel.label


def test_induce_runs_the_cycle_collector_less_often_and_restores_it(monkeypatch):
    """Inside ``induce`` the collector's first threshold is at least COLLECT_EVERY; after it, and
    after an error inside, the caller's thresholds are back."""
    import gc
    import importlib

    module = importlib.import_module("hilp.learner.induce")  # hilp.learner.induce is also the function

    before = gc.get_threshold()
    seen = []
    monkeypatch.setattr(module, "_induce", lambda *args: seen.append(gc.get_threshold()))
    module.induce([], None)
    assert seen[0][0] >= module.COLLECT_EVERY and seen[0][1:] == before[1:]
    assert gc.get_threshold() == before

    def fails(*args):
        raise KeyError("inside")

    monkeypatch.setattr(module, "_induce", fails)
    with pytest.raises(KeyError):
        module.induce([], None)
    assert gc.get_threshold() == before
