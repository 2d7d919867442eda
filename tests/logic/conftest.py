import pytest

from hilp.logic.resources import shipped
from hilp.logic.rulefile import load_rules
from hilp.logic.signature import Signature
from hilp.logic.simulate import Simulator


@pytest.fixture(scope="session")
def room_sig():
    return Signature.from_file(shipped("room", "signature.lp"))


@pytest.fixture(scope="session")
def room_sim(room_sig):
    return Simulator(load_rules(shipped("room", "reference.lp"), room_sig), room_sig)


@pytest.fixture(scope="session")
def nav_sig():
    return Signature.from_file(shipped("robot_nav", "signature.lp"))


@pytest.fixture(scope="session")
def nav_sim(nav_sig):
    return Simulator(load_rules(shipped("robot_nav", "reference.lp"), nav_sig), nav_sig)
