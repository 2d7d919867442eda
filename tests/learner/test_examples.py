"""Learning tasks: closed-world labels per target, don't-care atoms, merged identical worlds."""

from hilp.learner.coverage import Examples, cover
from hilp.learner.examples import build_tasks
from hilp.logic.asp import parse_atom
from hilp.logic.refinement import Refiner
from hilp.logic.transitions import Transition


def atoms(text):
    return frozenset(parse_atom(a) for a in text.split())


S = atoms("reach_room(1) visited(1) connect(1,2) connect(2,1) has_key_color(green)")
S2 = atoms("reach_room(2) visited(1) visited(2) connect(1,2) connect(2,1) has_key_color(red) room_has_key_color(2,red)")


def tasks_by_name(transitions, sig):
    return {str(t.target): t for t in build_tasks(transitions, sig)}


def test_success_is_a_positive_and_failure_a_negative_of_the_attempted_subgoal(room):
    ok = Transition(S, parse_atom("reach_room(2)"), S2, True)
    fail = Transition(S, parse_atom("reach_room(3)"), S, False)
    pre = tasks_by_name([ok, fail], room.sig)["reach_room/1"]
    assert [sorted(map(str, p)) for p in pre.positives] == [["reach_room(2)"], []]
    ex = Examples(pre)
    root = Refiner(room.sig, "precondition").roots()[0]
    (ids,) = cover(ex, [root], range(len(pre)))
    assert sorted(ex.label[i] for i in ids) == [0, 1]  # the failed attempt is a negative


def test_add_effect_ignores_atoms_true_before_and_delete_labels_atoms_true_before(room):
    t = Transition(S, parse_atom("reach_room(2)"), S2, True)
    tasks = tasks_by_name([t], room.sig)
    add = tasks["has_key_color/1"]
    assert sorted(map(str, add.positives[0])) == ["has_key_color(red)"]
    assert sorted(map(str, add.ignored[0])) == ["has_key_color(green)"]
    visited = tasks["visited/1"]
    assert sorted(map(str, visited.positives[0])) == ["visited(2)"]
    assert sorted(map(str, visited.ignored[0])) == ["visited(1)"]  # deriving it again changes nothing
    delete = tasks["del(has_key_color/1)"]
    assert sorted(map(str, delete.positives[0])) == ["del(has_key_color(green))"]
    assert tasks["del(visited/1)"].positive_weight() == 0


def test_closed_world_makes_every_other_derived_atom_a_negative(room):
    t = Transition(S, parse_atom("reach_room(2)"), S2, True)
    add = tasks_by_name([t], room.sig)["visited/1"]
    ex = Examples(add)
    too_general = Refiner(room.sig, "effect").canonical(room.reference.effect[0])  # visited(X) :- reach_room(X).
    (ids,) = cover(ex, [too_general], [0])
    assert [ex.label[i] for i in ids] == [1]
    from hilp.logic.parse import parse_program

    wide = parse_program("#program effect.\nvisited(Y) :- reach_room(X), connect(X,Y).\nvisited(Y) :- reach_room(X), connect(Y,X).\n", "<t>").parts["effect"]
    ids = cover(ex, list(wide), [0])
    # connect(2,1) derives visited(1): true before, so don't care; nothing else is derived
    assert all(len(i) == 0 for i in ids)


def test_identical_worlds_merge_with_their_count_as_weight(room):
    fail = Transition(S, parse_atom("reach_room(3)"), S, False)
    pre = tasks_by_name([fail] * 5, room.sig)["reach_room/1"]
    assert len(pre) == 1 and pre.weights == [5]
