"""`hilp induce` on the shipped example logs writes the shipped reference rules (up to names)."""

import pytest

from hilp.learner.induce import Settings, induce
from hilp.logic.resources import shipped
from hilp.logic.rulefile import load_rules, render
from hilp.logic.signature import Signature
from hilp.logic.transitions import read_log

from .test_induce import canonical_set


@pytest.mark.parametrize("domain", ["room", "robot_nav"])
def test_example_log_gives_reference_rules(domain):
    sig = Signature.from_file(shipped(domain, "signature.lp"))
    reference = load_rules(shipped(domain, "reference.lp"), sig)
    log = read_log(shipped(domain, "example.jsonl"), sig)
    learned = induce(log, sig, Settings(seed=0)).rules
    # The robot_nav example uses four colours: rules for the absent test colours cannot be learned.
    present = {a.pred for t in log for a in t.state}
    wanted = type(reference)(
        tuple(c for c in reference.precondition if all(a.pred in present or a.pred == "cur_act" for a in c.body_atoms())),
        tuple(c for c in reference.effect if all(a.pred in present for a in c.body_atoms())),
    )
    assert canonical_set(learned, sig) == canonical_set(wanted, sig), render(learned)
