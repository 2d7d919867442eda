"""Exact recovery of the rules that produced a log: room, robot navigation, a five-literal body,
the delete rule with `!=`, under noise; determinism; what a learned file looks like."""

import pytest

from hilp.learner.induce import Settings, induce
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


def test_generators_agree_with_their_reference_rules(room, nav, chain):
    for domain in (room, nav, chain):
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
