"""``--agent ilp``: the paper's method, Algorithm 1 (Appendix B).

Real episodes act through the subtask solver (:meth:`Hierarchy.real_episode`); each real
transition (ŝ, p, ŝ', r_e) goes into the rule model's buffer, which checks it against the current
rules and re-learns them from the buffer after an episode in which something was unexplained
(:mod:`.rule_model`, the refine/retrain of lines 18 and 27–28). The current rules are exported to
``DIR/rules.lp`` after each update.

Between real episodes the agent plays ``model_episodes`` episodes in the learned model (the
paper alternates one of each; more is allowed): ŝ' is simulated by clingo from the ``.lp`` rules
(:meth:`RuleModel.predict`), r_e comes from the subtask table (R, t, n) learned on real episodes
— a predicted failure never earns more than −ξ0 — and the episode ends when the environment's goal
atom holds or after ``t_max`` steps. No environment step is taken, so they cost no samples.

A model episode starts from the labelled start state of the real episodes plus every property
observed on this map so far (properties are constant during learning, Section 4.1): the
environment is partially observable, and a model that knew only the start room could plan no
further than its doors. The subgoals on offer are those over the objects of that state — the rooms
known so far. A model episode stops, bootstrapping from Q, when it reaches a subgoal never reached
in a real episode (a room never entered): the model knows nothing of what lies beyond, and letting
it play on there would teach the high level that the frontier is a dead end.

Real episodes are directed by planning in the learned rules (:mod:`.explore`): with probability
1 − ε the agent attempts the first subgoal of the shortest plan, in the current rules, to the goal;
when the rules know no way there, the first subgoal of a plan to a frontier (a room named by a
known corridor or lock and entered fewer than ``frontier_visits`` times, attempted from a state
from which it was tried fewer than ``frontier_tries`` times, those the rules predict achievable
first, and one of those beyond the cap when no other is left; the target is kept for the episode).
A subgoal the rules predicted achievable that failed ``replan_after`` times in this episode is
left out of the plans for the rest of it (the rules are re-learned after it). Otherwise
(probability ε, or no plan), the ε-greedy choice of the Q table among the subgoals on offer that
the current rules predict achievable (all of them while there are no rules, or none is
predicted), except for a share ``try_unpredicted`` of the ε-draws, which are among all the
subgoals on offer.

Three departures from the paper's Algorithm 1, for what the rules already explain (docs/train.md,
"ilp from scratch on test1"): an attempt the rules predict to fail, and that fails, is not counted
in t(p, p') and n(p, p') and earns at most −ξ0 (:meth:`ILPAgent.expects`); the option is not
trained on an attempt whose failure the rules explain by the events of the state — a lock tried
with another key than the one that opens it (:meth:`ILPAgent.foreseen`); and the rule model does
not learn from a failure of a subgoal from a state in which it has succeeded
(:meth:`RuleModel.training_set`). The rule model learns from each real transition with every
property seen on the map so far added to its states (:meth:`ILPAgent.with_known`), the states the
agent asks its rules about; and a precondition clause keeps no literal whose only use is to exclude
a few failures (``ModelConfig.tolerance``): a logged failure may be the option's.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Optional

from hilp.logic.rulefile import RuleFile
from hilp.logic.transitions import Transition, current_subgoal

from . import explore
from .explore import canonical as canonical_state
from .hierarchy import AgentConfig, EpisodeResult, Hierarchy, goal_holds
from .rule_model import ModelConfig, RuleModel


@dataclass(frozen=True)
class ILPConfig:
    model_episodes: int = 1  # episodes in the learned model after each real episode (Algorithm 1 alternates 1:1)
    try_unpredicted: float = 0.2  # share of real exploratory draws among subgoals the rules call unachievable
    plan: bool = True  # direct real episodes by plans in the learned rules (to the goal, else to a frontier room)
    frontier_tries: int = 20  # real attempts of a frontier subgoal from one symbolic state before it is given up (least tried first), unless the rules call it achievable and no other is left
    replan_after: int = 2  # failures in one episode of a subgoal the rules call achievable before plans avoid it
    frontier_visits: int = 3  # a room stays on the frontier until entered this many times in real episodes
    model: ModelConfig = field(default_factory=ModelConfig)  # rule model


class ILPAgent(Hierarchy):
    """Algorithm 1: real episodes, a rule model learned from them, model episodes in its rules."""

    name = "ilp"

    def __init__(self, domain, config: AgentConfig = AgentConfig(), seed: int = 0, ilp: ILPConfig = ILPConfig(), rules: Optional[RuleFile] = None,
                 rules_text: Optional[str] = None):
        """``rules``: the rule file to start from; ``rules_text``: the text it was read from, whose
        comments and clause order the run's ``rules.lp`` keeps for the clauses it keeps."""
        super().__init__(domain, config, seed)
        self.ilp = ilp
        self.model = RuleModel(domain.signature, rules, ilp.model, seed, rules_text, frozenset(domain.ignore))
        self.event_sets: dict = {}  # the event sets of real states seen so far (ignored events aside), in order
        self.rules_from: Optional[str] = None  # the start file's path, for the header of DIR/rules.lp
        self.model_episodes_played = 0
        self.tries: dict = {}  # (state key, subgoal) -> real attempts, for the frontier
        self.entered: dict = {}  # subgoal -> real transitions that achieved it
        self.failed: dict = {}  # (state key, subgoal) predicted achievable -> failures in this episode
        self.target = None  # the frontier pair (state key, subgoal) being walked to in this episode
        self.directed = {"goal": 0, "frontier": 0, "q": 0}  # how real choices were made

    def episode(self, episodes: int) -> list:
        real = self.real_episode(episodes)
        self.model.add(self.with_known(real.transitions))
        self.model.update(self.real_episodes)
        out = [real]
        if self.model.n_rules:
            for _ in range(self.ilp.model_episodes):
                out.append(self.model_episode(episodes))
        return out

    def with_known(self, transitions: list) -> list:
        """The transitions as the rule model learns them: every property seen on this map so far
        added to both states, as :meth:`expects` and the planner add them to what they ask of the
        rules. Learnt from the bare labelled states, the rules are judged on less than they are
        used on: a clause that names a key's room is never refuted by a lock tried without the key
        while that room is out of sight, yet it lets the lock through once the room is known."""
        known = self.known
        return [replace(t, state=t.state | known, next_state=t.next_state | known) for t in transitions]

    def plan_step(self, state: frozenset):
        """(subgoal, why): the next subgoal of a plan in the learned rules, or (None, "none")."""
        d = self.domain
        start = state | self.known
        nodes = explore.search(start, self.model.predict_many, d.subgoals, self.q.key, frozenset(d.ignore), frozenset(k for k, n in self.failed.items() if n >= self.ilp.replan_after))
        step, why, self.target = explore.direct(start, d.goal, nodes, self.known, self.entered, self.tries, d.signature, d.subgoals, self.ilp.frontier_tries, self.ilp.frontier_visits, self.target,
                                                self.model.predict_many)
        return step, why

    def real_episode(self, episodes: int) -> EpisodeResult:
        self.failed, self.target = {}, None
        return super().real_episode(episodes)

    def expects(self, state: frozenset, subgoal) -> Optional[bool]:
        """The current rules' prediction for ``subgoal`` from ``state`` (every property seen on this
        map added), None while there are no rules. A lock tried without its key is a failure the
        rules explain: counting it in t(p, p') would condemn the subtask the key makes achievable
        (eq. (2) pools every key held), and training the option on it teaches the option, which
        does not see the key, that the door is a wall."""
        if not self.model.n_rules:
            return None
        return self.model.predict(canonical_state(state | self.known, self.domain.ignore), subgoal).success

    def foreseen(self, state: frozenset, subgoal) -> bool:
        """The rules say ``subgoal`` fails from ``state`` but succeeds from the same place with
        another set of events seen on this map (another key held): a failure the events explain,
        which the option, which does not see them, should not be trained on. Where the rules know
        no way at all (no lock clause learned yet) the option keeps learning from its trials."""
        if self.expects(state, subgoal) is not False:
            return False
        here = canonical_state(state | self.known, self.domain.ignore)
        events = self._events(here)
        base = here - events
        return any(self.model.predict(base | other, subgoal).success for other in list(self.event_sets)[-50:] if other != events)

    def _events(self, state: frozenset) -> frozenset:
        sig = self.domain.signature
        return frozenset(a for a in state if sig.role_of(a) == "event" and a.pred not in self.domain.ignore)

    def learns(self, state: frozenset, subgoal) -> bool:
        return not self.foreseen(state, subgoal)

    def observe(self, t: Transition, reward: float, done: bool) -> None:
        for s in (t.state, t.next_state):
            self.event_sets.setdefault(self._events(s), None)
        k = (self.q.key(t.state), str(t.subgoal))
        if not t.success and self.model.n_rules and self.model.predict(canonical_state(t.state | self.known, self.domain.ignore), t.subgoal).success:
            self.failed[k] = self.failed.get(k, 0) + 1  # the rules said it would work
        self.tries[k] = self.tries.get(k, 0) + 1
        if t.success:
            g = str(t.subgoal)
            self.entered[g] = self.entered.get(g, 0) + 1

    def choose(self, state: frozenset, offered: list, epsilon: float):
        explore_now = self.rng.random() < epsilon
        if self.model.n_rules and self.ilp.plan and not explore_now:
            step, why = self.plan_step(state)
            if step is not None:
                self.directed[why] += 1
                return step
        self.directed["q"] += 1
        if self.model.n_rules and (not explore_now or self.rng.random() >= self.ilp.try_unpredicted):
            feasible = [g for g, p in zip(offered, self.model.predict_many(state, offered)) if p.success]
            if feasible:
                offered = feasible
        if explore_now:
            return offered[int(self.rng.integers(len(offered)))]
        return self.q.greedy(state, offered, self.rng)

    def model_episode(self, episodes: int) -> EpisodeResult:
        """One episode in the learned model: no environment step is taken."""
        d, c = self.domain, self.config
        eps = self.epsilon(episodes)
        state = self.initial | self.known
        goal = d.goal
        out = EpisodeResult(True, False, 0.0, 0, 0, eps)
        for _ in range(c.t_max):
            offered = d.subgoals(state)
            if not offered:  # nothing on offer in the model's state: the model episode ends
                break
            p = self.q.act(state, offered, eps, self.rng)
            here = current_subgoal(state, d.signature)
            pred = self.model.predict(state, p)
            done = goal_holds(goal, pred.next_state)
            beyond = pred.success and current_subgoal(pred.next_state, d.signature) not in self.reached
            r = self.table.extrinsic(here, p)
            if not pred.success:
                r = min(r, -c.reward.xi0)
            r += c.goal_bonus if done else 0.0
            self.q.update(state, p, r, pred.next_state, [] if done else d.subgoals(pred.next_state), done)
            out.high_steps += 1
            out.ret += r
            state = pred.next_state
            if done:
                out.success = True
                break
            if beyond:
                break
        self.model_episodes_played += 1
        return out

    def rules_text(self) -> Optional[str]:
        return self.model.text

    def current_rules(self) -> Optional[RuleFile]:
        return self.model.rules

    @property
    def n_rules(self) -> int:
        return self.model.n_rules

    def to_json(self) -> dict:
        out = super().to_json()
        out["model"] = self.model.to_json()
        out["model_episodes_played"] = self.model_episodes_played
        out["tries"] = [[k, g, n] for (k, g), n in self.tries.items()]
        out["directed"] = self.directed
        out["entered"] = self.entered
        out["event_sets"] = [sorted(str(a) for a in e) for e in self.event_sets]
        return out

    def load(self, tensors: dict, state: dict) -> None:
        super().load(tensors, state)
        self.model.load_json(state["model"])
        self.model_episodes_played = state["model_episodes_played"]
        from hilp.logic.asp import parse_atom

        self.event_sets = {frozenset(parse_atom(a, "<checkpoint event set>") for a in e): None for e in state.get("event_sets", [])}
        self.tries = {(k, g): n for k, g, n in state["tries"]}
        self.directed = dict(state["directed"])
        self.entered = dict(state["entered"])
