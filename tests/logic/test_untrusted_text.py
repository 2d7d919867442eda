"""ASP text from other people: the lexical scanner agrees with clingo on what is code, and refuses
#include, NUL, BOM, invalid UTF-8, non-ASCII code, out-of-range numbers and deep nesting."""

import clingo.ast as ast
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from hilp.logic import limits
from hilp.logic.errors import InputError, LimitError, UnsafeInputError
from hilp.logic.fileio import read_text
from hilp.logic.parse import parse_program, scan
from hilp.logic.rulefile import load_rules
from hilp.logic.signature import Signature


@pytest.fixture(scope="module")
def included(tmp_path_factory):
    path = tmp_path_factory.mktemp("inc") / "other.lp"
    path.write_text("hilp_included_marker.\n")
    return str(path)


# Pieces that change clingo's lexical state: comment openers and closers, line comments, quotes,
# escapes, newlines, and code around them.
PIECES = ["%*", "*%", "%", "*", "\n", '"', "\\", '\\"', "\\\\", "\\n", "#!", "#", " ", "a.", "b :- a.", "(", ")", "x", "INC", "#includex", "%**%"]


def clingo_reads(text: str) -> tuple[bool, bool]:
    """(clingo opened the included file, clingo parsed the text without an error)."""
    statements: list = []
    try:
        ast.parse_string(text, statements.append, logger=lambda *_: None, message_limit=0)
        ok = True
    except RuntimeError:
        ok = False
    return any(s.location.begin.filename != "<string>" for s in statements), ok


def scanner_refuses_include(text: str) -> bool:
    try:
        scan(text, "t.lp")
    except UnsafeInputError:
        return True
    return False


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.lists(st.sampled_from(PIECES), max_size=24))
def test_scanner_finds_every_include_clingo_would_open(included, pieces):
    text = "".join(f'#include "{included}".' if p == "INC" else p for p in pieces)
    opened, parsed = clingo_reads(text)
    refused = scanner_refuses_include(text)
    if opened:
        assert refused, text
    if parsed and refused:
        assert opened, text  # on text clingo accepts, the scanner refuses exactly what clingo opens


@pytest.mark.parametrize(
    "text",
    [
        '%* %* *% *% #include "X".',  # the case: nested block comments
        '%* % *%\n *% #include "X".',  # a line comment inside a block comment hides its *%
        'p("a\\"b %"). #include "X".',  # an escaped quote does not end the string
        "#! a line comment\n#include \"X\".",
    ],
)
def test_include_after_tricky_comments_is_refused(included, text):
    text = text.replace('"X"', f'"{included}"')
    assert clingo_reads(text)[0]
    with pytest.raises(UnsafeInputError, match="#include is refused"):
        parse_program(text, "t.lp")


def test_include_inside_comments_and_strings_is_not_code():
    scan('%* #include "x". %* *% #include "y". *%\n% #include "z".\np("#include").', "t.lp")


def test_include_of_dev_stdin_is_refused_without_reading(tmp_path, room_sig):
    path = tmp_path / "inc.lp"
    path.write_text('#program precondition.\nreach_room(Y) :- cur_act(X,Y), connect(X,Y).\n%* %* *% *% #include "/dev/stdin".\n')
    with pytest.raises(UnsafeInputError, match=r"inc.lp:3:13: #include is refused"):
        load_rules(path, room_sig)


def test_include_in_a_signature_is_refused(tmp_path):
    with pytest.raises(UnsafeInputError, match="s.lp:2:1: #include"):
        Signature.from_text('subgoal(at, 1).\n#include "/dev/stdin".\n', "s.lp")


def test_script_in_a_signature_is_refused_not_echoed():
    with pytest.raises(UnsafeInputError) as err:
        Signature.from_text("subgoal(at, 1).\n#script (python)\nimport os\nos.system('x')\n#end.\n", "s.lp")
    assert str(err.value) == "s.lp:2:1: #script is refused: it would run code (pass --allow-scripts to allow it)"


@pytest.mark.parametrize(
    "text, where, fragment",
    [
        ("#program effect.\nvisited(X) :- reach_room(X).\0 has_key_color(red).", "f.lp:2:29", "NUL byte"),
        ("\ufeff#program effect.", "f.lp:1:1", "byte-order mark"),
        ("#program effect.\nvisitéd(X) :- reach_room(X).", "f.lp:2:6", "non-ASCII"),
        ("#program effect.\nvisited(4294967298) :- reach_room(1).", "f.lp:2:9", "outside clingo's range"),
        ("#program effect.\nvisited(0x100000000) :- reach_room(1).", "f.lp:2:9", "outside clingo's range"),
        ("#program effect.\np(" + "f(" * 500 + "1" + ")" * 501 + ".", "f.lp:2:", "over the limit depth=64"),
    ],
)
def test_broken_text_is_refused_with_its_place(text, where, fragment):
    with pytest.raises(InputError) as err:
        parse_program(text, "f.lp")
    assert str(err.value).startswith(where) and fragment in str(err.value)


def test_non_ascii_in_comments_and_strings_is_fine():
    parsed = parse_program('% café\n#program p.\na("naïve").\n%* ünïcode *%\n', "f.lp")
    assert [str(c) for c in parsed.parts["p"]] == ['a("naïve").']


def test_largest_number_is_accepted():
    assert [str(c) for c in parse_program("#program p.\na(2147483647).", "f.lp").parts["p"]] == ["a(2147483647)."]


def test_invalid_utf8_names_line_and_column(tmp_path):
    path = tmp_path / "r.lp"
    path.write_bytes(b"#program effect.\nab\xff(X).\n")
    with pytest.raises(InputError, match=r"r.lp:2:3: not UTF-8 text \(byte 0xff\)"):
        read_text(path, "rule file")


def test_text_size_is_bounded(tmp_path):
    path = tmp_path / "big.lp"
    path.write_text("% " + "x" * 200 + "\n")
    with limits.configured(text_bytes=100), pytest.raises(LimitError, match=r"over the limit text_bytes=100 \(raise it with --limit text_bytes="):
        read_text(path, "rule file")
    assert read_text(path, "rule file").startswith("% x")


def test_a_statement_from_another_file_is_refused_even_past_the_scanner(included, monkeypatch):
    import hilp.logic.parse as parse

    monkeypatch.setattr(parse, "scan", lambda *a, **k: None)  # as if the scanner missed it
    with pytest.raises(UnsafeInputError, match=r"t.lp: a statement read from .*other.lp: #include is refused"):
        parse.parse_program(f'#program p.\n#include "{included}".\n', "t.lp")


@settings(max_examples=200, deadline=None)
@given(st.integers(0, 2**40), st.sampled_from(["{:d}", "0x{:x}", "0x{:X}", "0b{:b}"]))
@example(2**31 - 1, "{:d}")
@example(2**31, "{:d}")
@example(2**32 + 2, "{:d}")
@example(2**32, "0x{:x}")
def test_scanner_refuses_exactly_the_numbers_clingo_would_wrap(n, form):
    text = f"p({form.format(n)})."
    statements: list = []
    ast.parse_string(text, statements.append)
    read = statements[-1].head.atom.symbol.arguments[0].symbol.number
    try:
        scan(text, "t.lp")
        refused = False
    except InputError:
        refused = True
    assert refused == (read != n), (text, read)
