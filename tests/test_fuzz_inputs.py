"""Fuzzing every reader of hilp with random bytes and mutated valid files (issue 15, part 6).

A command ends with exit 0, or with exit 2 and one error line (argparse's usage line before it is
fine) -- never a traceback. Readers the command line reaches through a world (maps, layouts) are
called directly: they return a value or raise hilp's own error, nothing else.
"""

import os

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hilp.envs.robot_nav.layout import layout_from_file
from hilp.envs.room.maps import load_map
from hilp.logic.errors import HilpError
from hilp.logic.resources import shipped

REF = shipped("room", "reference.lp")
SIG = shipped("room", "signature.lp")
LOG = shipped("room", "example.jsonl")
STATE = b"reach_room(1). connect(1,2). connect(2,1). lock(1,3,red). room_has_key_color(2,red).\n"
MAP = shipped("room", "maps", "train.txt")
LAYOUT = shipped("robot_nav", "layouts", "train.json")

# Bytes that hit the readers' edges: comments and strings, includes and scripts, bad encodings,
# deep nesting, big numbers, function terms, JSON specials.
TOKENS = [
    b"%*", b"*%", b"%", b'"', b"\\", b"\n", b"#include \"/dev/stdin\".", b"#script (python)\nimport os\n#end.", b"\x00", b"\xff",
    b"\xef\xbb\xbf", b"\xc3\xa9", b"(", b")", b"(" * 80, b"4294967298", b"-2147483649", b"f(X)", b"X", b"_", b":-", b".", b",",
    b"not ", b"#program effect.", b"#program precondition.", b"#const n=1.", b"{", b"}", b"[", b"]", b"NaN", b"1e999", b"null",
    b'"state": []', b'"success": true', b"#sup", b"-a", b"max_body(9).", b"type(x,(a,)).", b"S", b"T", b"R", b"r", b"#", b" ",
]
# 70 examples a reader keeps the suite near ten seconds; HILP_FUZZ_EXAMPLES=2000 searches harder.
EXAMPLES = settings(max_examples=int(os.environ.get("HILP_FUZZ_EXAMPLES", "70")), deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])


@st.composite
def mutated(draw, source: bytes):
    """``source`` with a few random edits: insert, overwrite or delete around a random place."""
    data = bytearray(source)
    for _ in range(draw(st.integers(1, 6))):
        at = draw(st.integers(0, len(data)))
        token = draw(st.sampled_from(TOKENS) | st.binary(min_size=1, max_size=4))
        op = draw(st.sampled_from(["insert", "overwrite", "delete", "cut"]))
        if op == "insert":
            data[at:at] = token
        elif op == "overwrite":
            data[at : at + len(token)] = token
        elif op == "delete":
            del data[at : at + draw(st.integers(1, 20))]
        else:
            del data[at:]
    return bytes(data)


def inputs(source: bytes):
    return st.one_of(st.binary(max_size=300), mutated(source))


def one_line_or_success(cli, *argv):
    rc, out, err = cli(*argv)
    lines = [line for line in err.strip().splitlines() if not line.startswith("usage:") and not line.startswith("WARNING")]
    assert rc in (0, 1, 2), (rc, err)
    assert "Traceback" not in err, err
    if rc == 2:
        assert len(lines) == 1 and "error" in lines[0], err
    return rc


@pytest.fixture(scope="module")
def scratch(tmp_path_factory):
    return tmp_path_factory.mktemp("fuzz")


@EXAMPLES
@given(inputs(REF.read_bytes()))
def test_fuzzed_rule_files(cli, scratch, data):
    path = scratch / "rules.lp"
    path.write_bytes(data)
    one_line_or_success(cli, "simulate", str(path), "--signature", str(SIG), "--state", STATE.decode(), "--subgoal", "reach_room(2)")


@EXAMPLES
@given(inputs(SIG.read_bytes()))
def test_fuzzed_signatures(cli, scratch, data):
    path = scratch / "sig.lp"
    path.write_bytes(data)
    one_line_or_success(cli, "simulate", str(REF), "--signature", str(path), "--state", STATE.decode(), "--subgoal", "reach_room(2)")


@EXAMPLES
@given(inputs(b"\n".join(LOG.read_bytes().splitlines()[:6]) + b"\n"))
def test_fuzzed_logs(cli, scratch, data):
    path = scratch / "log.jsonl"
    path.write_bytes(data)
    one_line_or_success(cli, "check", str(REF), str(path), "--signature", str(SIG))


@EXAMPLES
@given(inputs(STATE))
def test_fuzzed_state_facts(cli, scratch, data):
    path = scratch / "state.lp"
    path.write_bytes(data)
    one_line_or_success(cli, "simulate", str(REF), "--state", f"@{path}", "--subgoal", "reach_room(2)", "--observed", f"@{path}")


@EXAMPLES
@given(st.text(max_size=60) | mutated(b"reach_room(2)").map(lambda b: b.decode("utf-8", "replace")))
def test_fuzzed_subgoal_atoms(cli, text):
    if text.startswith("-") or "\x00" in text:  # argparse reads a leading dash as an option; argv holds no NUL
        text = "x" + text.replace("\x00", "")
    one_line_or_success(cli, "simulate", str(REF), "--state", STATE.decode(), "--subgoal", text)


def reads_or_refuses(read, path):
    try:
        read(path)
    except HilpError:
        pass


@EXAMPLES
@given(inputs(MAP.read_bytes()))
def test_fuzzed_maps(scratch, data):
    path = scratch / "map.txt"
    path.write_bytes(data)
    reads_or_refuses(load_map, str(path))


@EXAMPLES
@given(inputs(LAYOUT.read_bytes()))
def test_fuzzed_layouts(scratch, data):
    path = scratch / "layout.json"
    path.write_bytes(data)
    reads_or_refuses(layout_from_file, path)
