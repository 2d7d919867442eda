"""Terms print as clingo prints them, and parse -> print -> parse round-trips."""

import clingo
import pytest
from hypothesis import given, settings

from hilp.logic.asp import parse_atom
from hilp.logic.errors import InputError, UnsafeInputError
from hilp.logic.parse import parse_program
from hilp.logic.resources import shipped
from hilp.logic.rulefile import RuleFile, render, rules_from_text
from hilp.logic.signature import Signature
from hilp.logic.terms import Atom, Clause, Const, Literal, Var, atom

from .strategies import atoms, clauses


@given(atoms(ground=True))
def test_ground_atom_prints_as_clingo_symbol(a):
    assert str(a) == str(clingo.parse_term(str(a)))


@given(atoms(ground=True))
def test_parse_atom_inverts_str(a):
    assert parse_atom(str(a)) == a


@settings(max_examples=200)
@given(clauses)
def test_clause_round_trips_through_clingo_parser(c):
    parsed = parse_program(f"#program p.\n{c}\n", "t.lp").parts["p"]
    assert parsed == [c]
    assert str(parsed[0]) == str(c)


def test_any_spelling_clingo_accepts_is_read():
    assert parse_atom("lock( 1 , 2,red )") == atom("lock", 1, 2, "red")
    assert parse_atom("visited_red") == Atom("visited_red")
    assert str(parse_atom('p(-3,"a b",(1,),f(x))')) == 'p(-3,"a b",(1,),f(x))'


@pytest.mark.parametrize("domain", ["room", "robot_nav"])
def test_shipped_reference_rules_round_trip(domain):
    sig = Signature.from_file(shipped(domain, "signature.lp"))
    text = shipped(domain, "reference.lp").read_text()
    rules = rules_from_text(text, sig, "ref.lp")
    again = rules_from_text(render(rules), sig, "again.lp")
    assert again == rules
    assert render(again) == render(rules)
    assert len(rules.precondition) >= 2 and len(rules.effect) >= 3


def test_zero_arity_atoms_in_heads_bodies_and_del():
    text = "#program p.\nvisited_red :- achieve_obj(X), is_red(X), not visited_blue.\ndel(visited_red) :- visited_red.\n"
    a, b = parse_program(text, "z.lp").parts["p"]
    assert a.head == Atom("visited_red")
    assert a.body[2] == Literal(Atom("visited_blue"), positive=False)
    assert b.head == Atom("del", (Const("visited_red"),))
    assert str(b) == "del(visited_red) :- visited_red."


def test_clause_comment_prints_above_and_is_ignored_by_equality():
    c = Clause(atom("p", "X"), (Literal(atom("q", "X")),), comment="weight 0.99\ncovers 3/0")
    assert str(c) == "% weight 0.99\n% covers 3/0\np(X) :- q(X)."
    assert c == Clause(atom("p", "X"), (Literal(atom("q", "X")),))


@pytest.mark.parametrize(
    "text, where, fragment",
    [
        ("#program p.\na(X :- b.", "f.lp:2:5", "syntax error"),
        ("#program p.\n{a}.", "f.lp:2:1", "choice"),
        ("#program p.\np(X+1) :- q(X).", "f.lp:2:3", "arithmetic"),
        ("#program p.\n:- a.", "f.lp:2:1", "integrity constraint"),
        ("#program p.\na :- 1 < X < 3, b(X).", "f.lp:2:6", "simple comparisons"),
        ("#const n = 3.", "f.lp:1:1", "unsupported statement"),
    ],
)
def test_unsupported_text_names_line_and_column(text, where, fragment):
    with pytest.raises(InputError) as err:
        parse_program(text, "f.lp")
    assert str(err.value).startswith(where + ": ")
    assert fragment in str(err.value)


def test_include_is_refused_before_clingo_opens_the_file(tmp_path):
    secret = tmp_path / "secret.lp"
    secret.write_text("this is not asp")
    text = f'% a comment with #include inside is fine\n#program p.\n  #include "{secret}".\n'
    with pytest.raises(UnsafeInputError) as err:
        parse_program(text, "f.lp")
    assert str(err.value).startswith("f.lp:3:3: #include is refused")


def test_script_is_refused_unless_allowed():
    text = "#script (python)\nimport os\n#end.\n#program p.\na.\n"
    with pytest.raises(UnsafeInputError, match="f.lp:1:1: #script is refused"):
        parse_program(text, "f.lp")
    parsed = parse_program(text, "f.lp", allow_scripts=True)
    assert parsed.scripts and "import os" in parsed.scripts[0]


def test_variables_and_safety():
    c = Clause(atom("p", "X"), (Literal(atom("q", "X", "Y")), Literal(atom("r", "Z"), positive=False)))
    assert c.variables() == [Var("X"), Var("Y"), Var("Z")]
    assert not c.is_safe()
    assert Clause(atom("p", "X"), (Literal(atom("q", "X", "Y")),)).is_safe()


def test_rule_file_value_is_plain_data():
    sig = Signature.from_file(shipped("room", "signature.lp"))
    rules = rules_from_text(shipped("room", "reference.lp").read_text(), sig)
    assert isinstance(rules, RuleFile)
    assert str(rules.effect[2]) == "del(has_key_color(D)) :- reach_room(X), room_has_key_color(X,C), has_key_color(D), D != C."


def test_atoms_show_as_clingo_text():
    from hilp.logic.terms import atom

    a = atom("lock", 1, 2, "red")
    assert repr(a) == str(a) == "lock(1,2,red)"
    assert repr([a]) == "[lock(1,2,red)]"
