"""The ilp agent's model episodes run in the .lp rules, through hilp.logic's simulator."""

import numpy as np

from hilp.agents.domains.room import RoomDomain, RoomSettings
from hilp.agents.hierarchy import AgentConfig
from hilp.agents.ilp_agent import ILPAgent, ILPConfig
from hilp.agents.solver import attempt
from hilp.logic.resources import shipped
from hilp.logic.rulefile import load_rules, rules_from_text
from hilp.logic.simulate import Simulator
from hilp.logic.terms import atom

SMALL = AgentConfig(trials=2, t_max=6)
ROOM = RoomSettings(budget=8)  # a trial of the option takes at most 8 low-level steps


def test_model_episode_queries_the_lp_rules_and_takes_no_env_step(locked_map):
    domain = RoomDomain(locked_map, ROOM)
    rules = load_rules(shipped("room", "reference.lp"), domain.signature)
    agent = ILPAgent(domain, SMALL, seed=0, ilp=ILPConfig(model_episodes=0), rules=rules)
    agent.episode(10)  # one real episode: the start state and the properties of room 1
    steps, world = agent.env_steps, domain.u.get_state()
    calls = []
    real = agent.model.simulator.simulate

    def spy(state, subgoal, observed=None):
        p = real(state, subgoal, observed)
        calls.append((state, subgoal, p))
        return p

    agent.model.simulator.simulate = spy
    agent.model._cache.clear()  # real episodes already asked the rules (exploration); ask again
    agent.reached.add(atom("reach_room", 2))
    result = agent.model_episode(10)
    assert result.model and 0 < len(calls) <= result.high_steps  # repeated queries come from the cache
    assert agent.env_steps == steps and domain.u.get_state() == world
    reference = Simulator(rules, domain.signature)
    for state, subgoal, p in calls:
        assert p == reference.simulate(state, subgoal)


def test_model_predictions_change_with_the_rule_file(locked_map):
    """A hand-edited rule file (no lock rule) makes the model deny the locked door."""
    domain = RoomDomain(locked_map)
    no_lock = rules_from_text("#program precondition.\nreach_room(Y) :- cur_act(X,Y), connect(X,Y).\n#program effect.\nvisited(X) :- reach_room(X).\n", domain.signature)
    with_lock = load_rules(shipped("room", "reference.lp"), domain.signature)
    state = domain.reset(seed=0)
    goal = atom("reach_room", 2)
    a = ILPAgent(domain, SMALL, rules=no_lock)
    b = ILPAgent(domain, SMALL, rules=with_lock)
    assert not a.model.predict(state, goal).success
    assert b.model.predict(state, goal).success


def test_rule_model_flags_unexplained_transitions_and_refits(locked_map):
    domain = RoomDomain(locked_map, ROOM)
    agent = ILPAgent(domain, SMALL, seed=0, ilp=ILPConfig(model_episodes=0))
    assert agent.model.n_rules == 0
    state = domain.reset(seed=0)
    t = attempt(domain, atom("reach_room", 2), domain.oracle(), 1, domain.record_budget, np.random.default_rng(0)).transition
    assert t.success and t.state == state
    assert agent.model.add([t]) == 1  # the empty rule file explains no success
    assert agent.model.update(episode=1)
    assert agent.model.n_rules > 0 and agent.model.explains(t)
    assert agent.model.add([t]) == 0
