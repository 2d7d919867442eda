"""hilp diff: clauses equal modulo variable names and body order; predictions compared on a log."""

from hypothesis import given, settings
from hypothesis import strategies as st

from hilp.commands.diff import compare
from hilp.logic.resources import shipped
from hilp.logic.rulefile import RuleFile, load_rules
from hilp.logic.signature import Signature
from hilp.logic.terms import Clause, Var, substitute

SIG = Signature.from_file(shipped("room", "signature.lp"))
REF = load_rules(shipped("room", "reference.lp"), SIG)
NAMES = ["A", "B", "C", "D", "K", "P", "Q", "R", "S", "W"]


def scrambled(c: Clause, data) -> Clause:
    variables = c.variables()
    names = data.draw(st.permutations(NAMES))[: len(variables)]
    renamed = substitute(c, {v: Var(n) for v, n in zip(variables, names)})
    body = data.draw(st.permutations(list(renamed.body)))
    return Clause(renamed.head, tuple(body))


@settings(max_examples=60, deadline=None)
@given(st.data())
def test_renamed_and_reordered_clauses_are_the_same(data):
    other = RuleFile(tuple(scrambled(c, data) for c in REF.precondition), tuple(scrambled(c, data) for c in REF.effect))
    for only_a, only_b, same in compare(REF, other).values():
        assert only_a == [] and only_b == []
    assert sum(same for _, _, same in compare(REF, other).values()) == len(REF.precondition) + len(REF.effect)


def test_diff_lists_the_missing_clauses_and_the_transitions_they_change(cli, tmp_path):
    b = tmp_path / "b.lp"
    b.write_text("#program precondition.\nreach_room(B) :- connect(A,B), cur_act(A,B).\n#program effect.\nvisited(R) :- reach_room(R).\n")
    ref, log = str(shipped("room", "reference.lp")), str(shipped("room", "example.jsonl"))
    rc, out, err = cli("diff", ref, str(b), "--log", log, "--signature", "room")
    assert rc == 1, err
    assert "precondition: 1 the same, 1 only in A, 0 only in B" in out
    assert f"- {ref}:13: reach_room(Y) :- cur_act(X,Y), lock(X,Y,C), has_key_color(C)." in out
    assert "effect: 1 the same, 2 only in A, 0 only in B" in out
    assert "predictions on" in out and "distinct transitions differ" in out and "A succeeds, B fails" in out
    rc, out, _ = cli("diff", ref, ref, "--log", log)
    assert rc == 0 and "0 of" in out
