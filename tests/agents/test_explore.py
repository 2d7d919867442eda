"""Planning in the learned rules directs the ilp agent: to the goal when the rules know a way,
else to a frontier room; the sdrl planner's quality constraint."""

from hilp.agents import explore, sdrl_encoding
from hilp.agents.domains.room import RoomDomain, RoomSettings
from hilp.agents.hierarchy import AgentConfig
from hilp.agents.ilp_agent import ILPAgent
from hilp.logic.resources import shipped
from hilp.logic.rulefile import load_rules, rules_from_text
from hilp.logic.terms import atom

SMALL = AgentConfig(trials=2, t_max=6)
ROOM = RoomSettings(budget=8)  # a trial of the option takes at most 8 low-level steps
NO_LOCK = "#program precondition.\nreach_room(Y) :- cur_act(X,Y), connect(X,Y).\n#program effect.\nvisited(X) :- reach_room(X).\n"


def test_plan_leads_to_the_goal_when_the_rules_know_the_way(locked_map):
    domain = RoomDomain(locked_map, ROOM)
    agent = ILPAgent(domain, SMALL, rules=load_rules(shipped("room", "reference.lp"), domain.signature))
    state = domain.reset(seed=0)  # room 1, holding the red key; the red lock leads to room 2
    assert agent.plan_step(state) == (atom("reach_room", 2), "goal")


def test_without_a_plan_the_frontier_room_is_tried_until_tries_run_out(locked_map):
    domain = RoomDomain(locked_map, ROOM)
    agent = ILPAgent(domain, SMALL, rules=rules_from_text(NO_LOCK, domain.signature))
    state = domain.reset(seed=0)
    agent.known = state
    assert agent.plan_step(state) == (atom("reach_room", 2), "frontier")
    agent.tries[(agent.q.key(state), "reach_room(2)")] = agent.ilp.frontier_tries
    assert agent.plan_step(state) == (None, "none")
    assert agent.target is None


def test_a_frontier_subgoal_is_tried_only_from_a_state_the_domain_can_run_it_from(locked_map):
    """The frontier is what the domain offers over the known properties; from each search state only
    those the domain offers there are candidates (MiniGrid offers no trial toward the object in hand)."""
    domain = RoomDomain(locked_map, ROOM)
    agent = ILPAgent(domain, SMALL, rules=rules_from_text(NO_LOCK, domain.signature))
    state = domain.reset(seed=0)
    agent.known = state
    assert agent.plan_step(state) == (atom("reach_room", 2), "frontier")
    offer = domain.subgoals
    domain.subgoals = lambda s, known=frozenset(): [g for g in offer(s, known) if not s or g != atom("reach_room", 2)]
    agent.target = None
    assert agent.plan_step(state) == (None, "none")


def test_frontier_rooms_are_those_named_by_a_property_and_rarely_entered(locked_map):
    domain = RoomDomain(locked_map)
    state = domain.reset(seed=0)
    assert explore.frontier_objects(state, {"reach_room(1)": 5}, domain.signature, domain.subgoals, visits=3) == {atom("reach_room", 2)}
    assert explore.frontier_objects(state, {"reach_room(1)": 5, "reach_room(2)": 3}, domain.signature, domain.subgoals, visits=3) == set()


def test_sdrl_planner_asks_for_a_better_plan_than_the_last():
    g1, g2 = atom("reach_room", 2), atom("reach_room", 3)
    trans = {(0, g1): (1, -5)}
    untried = {(0, g2): 100}
    best = sdrl_encoding.solve(sdrl_encoding.program(0, [1], trans, untried, horizon=3, last_quality=-5))
    assert best == [(0, g2)]  # the optimistic untried transition beats the known way to the goal
    assert sdrl_encoding.solve(sdrl_encoding.program(0, [1], trans, untried, horizon=3, last_quality=100)) is None
    assert sdrl_encoding.solve(sdrl_encoding.program(0, [1], trans, {}, horizon=3)) == [(0, g1)]


def test_sdrl_state_round_trips_through_a_checkpoint(open_map):
    from hilp.agents.sdrl import SDRLAgent

    domain = RoomDomain(open_map, ROOM)
    agent = SDRLAgent(domain, SMALL, seed=3)
    for _ in range(2):
        agent.episode(5)
    copy = SDRLAgent(RoomDomain(open_map, ROOM), SMALL, seed=3)
    copy.load(agent.tensors(), agent.to_json())
    assert copy.to_json() == agent.to_json()
    assert (agent.trans or agent.fails) and agent.stats["calls"] > 0


def test_an_episode_ends_where_the_world_offers_nothing_to_try(locked_map):
    """A world whose offer is empty (MiniGrid with only the object in hand and the agent's own place
    seen, say): real, model and evaluation episodes end there, unsolved, with no attempt."""
    from hilp.agents.evaluate import greedy_episode
    from hilp.agents.hdqn import HDQNAgent

    for make in (lambda d: ILPAgent(d, SMALL, rules=load_rules(shipped("room", "reference.lp"), d.signature)), lambda d: HDQNAgent(d, SMALL, seed=0)):
        domain = RoomDomain(locked_map, ROOM)
        domain.subgoals = lambda state, known=frozenset(): []
        agent = make(domain)
        results = agent.episode(1)
        assert results and not results[0].success and results[0].high_steps == 0 and results[0].env_steps == 0
        assert all(r.high_steps == 0 for r in results)
        assert greedy_episode(agent, seed=0)["high_steps"] == 0
