"""A lock tried before its key is found (issue 17): the failures the rules foresee condemn neither
the subtask nor the option, and the frontier through a door the rules call open is not given up."""

from hilp.agents.domain import make
from hilp.agents.explore import Node, direct
from hilp.agents.hierarchy import AgentConfig
from hilp.agents.ilp_agent import ILPAgent, ILPConfig
from hilp.logic.resources import shipped
from hilp.logic.rulefile import load_rules
from hilp.logic.signature import Signature
from hilp.logic.simulate import Prediction
from hilp.logic.terms import Atom, Const

THREE = """\
; the red key lies in room 1, west of the start room 2; the target room 3 lies east, behind a red lock
#############
#..r#S..#...#
#.......R..T#
#...#...#...#
#############
"""


class Oracle:
    """The room oracle as a learning option that counts the steps it is trained on, per subgoal."""

    epsilon = 0.0
    eta = 1.0

    def __init__(self, inner):
        self.inner, self.trained, self.subgoal = inner, {}, None

    def __getattr__(self, name):
        return getattr(self.inner, name)

    def begin(self, subgoal, x):
        self.subgoal = subgoal
        return self.inner.begin(subgoal, x)

    def observe(self, *args, **kwargs):
        self.trained[self.subgoal] = self.trained.get(self.subgoal, 0) + 1


def room(n: int) -> Atom:
    return Atom("reach_room", (Const(n),))


def three_room_agent(tmp_path) -> ILPAgent:
    """The ilp agent on the map THREE, started from the reference rules."""
    path = tmp_path / "three.txt"
    path.write_text(THREE)
    domain = make("room", str(path))
    return ILPAgent(domain, AgentConfig(trials=2, t_max=12), 0, ILPConfig(), load_rules(shipped("room", "reference.lp"), domain.signature))


def test_a_lock_tried_before_its_key_is_taken_once_the_key_is_held(tmp_path):
    agent = three_room_agent(tmp_path)
    domain = agent.domain
    agent.option = option = Oracle(domain.oracle())  # a low level that achieves what the world allows
    script = [room(3)] * 7 + [room(1), room(2)]  # the lock without its key, seven times; then the key
    rewards = []
    agent.epsilon = lambda episodes: 0.0  # the agent's own choices are its greedy ones
    agent.choose = lambda state, offered, eps: script.pop(0) if script else ILPAgent.choose(agent, state, offered, eps)
    update = agent.q.update
    agent.q.update = lambda s, p, r, *rest: (rewards.append((p, r)), update(s, p, r, *rest))
    result = agent.real_episode(10)
    t = result.transitions
    assert [x.success for x in t[:7]] == [False] * 7
    assert all(not agent.expects(x.state, x.subgoal) for x in t[:7])  # the rules foresaw each failure
    red = Atom("has_key_color", (Const("red"),))
    assert t[7].success and red in t[7].next_state
    # the agent's own choice, key in hand: the lock subtask, and through it the goal
    assert len(t) == 10 and t[9].subgoal == room(3) and t[9].success and result.success
    assert option.trained[room(3)] == t[9].steps  # the option trained on the trial through the lock
    # once the key has been held, a keyless try at the lock is a failure the events explain:
    # the option, which does not see the key, is not trained on it
    assert agent.foreseen(t[0].state, room(3)) and not agent.learns(t[0].state, room(3))
    assert agent.learns(t[9].state, room(3)) and agent.learns(t[0].state, room(1))
    pair = agent.table.get(room(2), room(3))
    assert pair.n == 1 and pair.t == 1.0  # the seven foreseen failures are not counted in t and n
    xi0, xi1 = agent.config.reward.xi0, agent.config.reward.xi1
    assert [r for _, r in rewards[:7]] == [-xi0] * 7  # a foreseen failure earns −ξ0, never −ξ1
    assert rewards[9][1] == pair.R + agent.config.goal_bonus > -xi1  # the mature subtask earns R(p, p')


def _node(state, parent=None, subgoal=None, depth=0):
    return Node(frozenset(state), parent, subgoal, depth)


def test_the_frontier_prefers_and_keeps_the_door_the_rules_call_open():
    sig = Signature.from_file(shipped("room", "signature.lp"))
    connect, lock = Atom("connect", (Const(1), Const(2))), Atom("lock", (Const(1), Const(3), Const("red")))
    red = Atom("has_key_color", (Const("red"),))
    without, with_key = {room(1), connect, lock}, {room(1), connect, lock, red}
    nodes = {"a": _node(without), "b": _node(with_key, "a", room(1), 1)}
    known = frozenset({connect, lock})
    entered = {str(room(1)): 5, str(room(2)): 5}  # room 3 is the only frontier

    def predict(state, subgoals):  # the reference rules: the lock opens with its key
        return [Prediction(g, g != room(3) or red in state, state, frozenset()) for g in subgoals]

    offer = lambda state, props: [room(1), room(2), room(3)]
    # nearest first would be the keyless state "a"; the rules send the agent to the lock with its key
    assert direct(frozenset(without), frozenset({room(9)}), nodes, known, entered, {}, sig, offer, 3, 1, None, predict) == (room(1), "frontier", ("b", room(3)))
    # every try used up: the door the rules call open stays the way on; the keyless one does not
    tries = {("a", str(room(3))): 3, ("b", str(room(3))): 3}
    assert direct(frozenset(without), frozenset({room(9)}), nodes, known, entered, tries, sig, offer, 3, 1, None, predict) == (room(1), "frontier", ("b", room(3)))
    # without predictions (no rules yet): least tried, nearest, and capped as before
    assert direct(frozenset(without), frozenset({room(9)}), nodes, known, entered, {}, sig, offer, 3, 1, None) == (room(3), "frontier", None)
    assert direct(frozenset(without), frozenset({room(9)}), nodes, known, entered, tries, sig, offer, 3, 1, None)[:2] == (None, "none")


def test_failures_where_the_subgoal_has_succeeded_are_not_negatives(tmp_path):
    from hilp.agents.rule_model import RuleModel
    from hilp.logic.transitions import Transition

    sig = Signature.from_file(shipped("room", "signature.lp"))
    red = Atom("has_key_color", (Const("red"),))
    lock = Atom("lock", (Const(2), Const(3), Const("red")))
    visited = lambda n: Atom("visited", (Const(n),))
    s = frozenset({room(2), lock, red, visited(2)})
    ok = Transition(s, room(3), frozenset({room(3), lock, red, visited(2), visited(3)}), True)
    option_failed = Transition(s | {visited(1)}, room(3), s | {visited(1)}, False)  # the same state, visited aside
    keyless = Transition(frozenset({room(2), lock, visited(2)}), room(3), frozenset({room(2), lock, visited(2)}), False)
    model = RuleModel(sig, ignore=frozenset({"visited"}))
    model.add([ok] + [option_failed] * 30 + [keyless] * 3)
    assert model.training_set() == [ok] + [keyless] * 3


def test_the_event_sets_seen_survive_a_checkpoint(tmp_path):
    agent = three_room_agent(tmp_path)
    red = Atom("has_key_color", (Const("red"),))
    agent.event_sets = {frozenset(): None, frozenset({red}): None}
    state = agent.domain.reset(seed=0)
    assert agent.foreseen(state, room(3))  # keyless at the red lock, the red key held before
    copy = three_room_agent(tmp_path)
    copy.load(agent.tensors(), agent.to_json())
    assert list(copy.event_sets) == list(agent.event_sets) and copy.foreseen(state, room(3))
