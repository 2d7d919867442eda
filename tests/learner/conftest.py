import importlib.util
from pathlib import Path

import pytest

from hilp.logic.resources import shipped
from hilp.logic.rulefile import load_rules
from hilp.logic.signature import Signature

HERE = Path(__file__).resolve().parent


def _load_synthetic():
    spec = importlib.util.spec_from_file_location("hilp_test_synthetic", HERE / "synthetic.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


synthetic = _load_synthetic()


class Domain:
    def __init__(self, name, signature, reference, generate):
        self.name = name
        self.sig = Signature.from_file(signature)
        self.reference = load_rules(reference, self.sig)
        self.generate = generate


@pytest.fixture(scope="session")
def gen():
    return synthetic


@pytest.fixture(scope="session")
def room():
    return Domain("room", shipped("room", "signature.lp"), shipped("room", "reference.lp"), synthetic.room_log)


@pytest.fixture(scope="session")
def nav():
    return Domain("robot_nav", shipped("robot_nav", "signature.lp"), shipped("robot_nav", "reference.lp"), synthetic.nav_log)


@pytest.fixture(scope="session")
def chain():
    d = synthetic.DATA / "chain"
    return Domain("chain", d / "signature.lp", d / "reference.lp", synthetic.chain_log)


@pytest.fixture(scope="session")
def hold():
    d = synthetic.DATA / "hold"
    return Domain("hold", d / "signature.lp", d / "reference.lp", synthetic.hold_log)
