"""``--agent sdrl``: SDRL (Lyu et al. 2019) without transition knowledge, the paper's planning baseline.

SDRL has three parts: a symbolic planner (clingo over an action description), a controller of
options learned from intrinsic reward, and a meta-controller that learns, by R-learning, the value
of each symbolic transition and feeds it back to the planner as the plan's quality. The paper
compares against SDRL "with its action description stripped of transition knowledge"; so here:

- **Planner** (:mod:`.sdrl_encoding`): clingo plans over the symbolic transitions experienced so
  far — memorised exactly, (state, subgoal) → next state, never generalised to other states — and
  over the transitions not learned yet, which carry an optimistic value and an unknown outcome (a
  plan may end with one). States are the high-level Q table's keys (subgoal and events).
- **Plan-improvement loop**: at the start of each episode the planner is asked for a plan whose
  quality (the sum of its transitions' values under the current meta-controller) is higher than
  the last episode's plan's; when there is none the plan has converged and the best plan is used
  (found by asking for better plans until there is none). Within an episode, when the world does
  not do what the plan expected (a failure, an unknown outcome) the agent replans from where it is.
- **Meta-controller**: R-learning (Schwartz 1993, as SDRL uses it) of R(s, g) and the average
  reward ρ from each real transition, with the reward of eq. (2) — R(p, p') once the subtask's
  option counts as learned (success ≥ ``learned``, SDRL's 90 %), −ξ0 or −ξ1 otherwise — and the
  goal bonus.
- **Controller**: the same goal-conditioned DQN option and subtask solver as every agent.

A transition counts as "untried" (optimistic) until it has succeeded once or has failed
``reward.max_tries`` times (the N of eq. 2), so one failure of an immature option does not rule a
transition out for good.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

from hilp.logic.terms import Atom
from hilp.logic.transitions import Transition, current_subgoal

from . import sdrl_encoding
from .hierarchy import AgentConfig, EpisodeResult, Hierarchy


@dataclass(frozen=True)
class SDRLConfig:
    horizon: int = 16  # longest plan (high-level steps) the SDRL planner is asked for
    optimistic: float = 10.0  # value of a transition not learned yet, in a plan's quality
    beta: float = 0.05  # R-learning step size of the average reward ρ
    learned: float = 0.9  # success rate at which an option counts as learned (SDRL)
    scale: float = 10.0  # values are handed to clingo as integers: round(scale × value)
    ascend: int = 2  # most extra planner calls spent climbing toward the best plan (each asks for a better one)


class SDRLAgent(Hierarchy):
    """Planner over memorised transitions + R-learning meta-controller + the shared options."""

    name = "sdrl"

    def __init__(self, domain, config: AgentConfig = AgentConfig(), seed: int = 0, sdrl: SDRLConfig = SDRLConfig()):
        super().__init__(domain, config, seed)
        self.sdrl = sdrl
        self.ids: dict = {}  # state key -> integer id used in the plans
        self.offers: dict = {}  # state id -> subgoals offered there (text)
        self.trans: dict = {}  # (state id, subgoal text) -> next state id, from successes
        self.fails: dict = {}  # (state id, subgoal text) -> failed attempts
        self.R: dict = {}  # (state id, subgoal text) -> R-learning value
        self.rho = 0.0
        self.goals: set = set()  # state ids in which the task's goal holds
        self.last_plan: list = []  # [(state id, subgoal text)] of the last episode's first plan
        self.plan: list = []  # what is left of the current plan
        self.planned_now = False
        self.stats = {"improved": 0, "converged": 0, "replans": 0, "calls": 0}

    # -- the symbolic state ----------------------------------------------------------------------
    def sid(self, state: frozenset) -> int:
        k = self.q.key(state)
        i = self.ids.get(k)
        if i is None:
            i = self.ids[k] = len(self.ids)
        goal = self.domain.goal  # a set of atoms that must all hold
        if goal <= state:
            self.goals.add(i)
        return i

    def value(self, s: int, g: str) -> float:
        if self._untried(s, g):
            return self.sdrl.optimistic
        return self.R.get((s, g), 0.0)

    def _untried(self, s: int, g: str) -> bool:
        return (s, g) not in self.trans and self.fails.get((s, g), 0) < self.config.reward.max_tries

    # -- planning --------------------------------------------------------------------------------
    def _facts(self, start: int, last_quality=None) -> str:
        c = self.sdrl
        trans = {(s, _atom(g)): (s2, round(c.scale * self.R.get((s, g), 0.0))) for (s, g), s2 in self.trans.items()}
        untried = {(s, _atom(g)): round(c.scale * c.optimistic) for s, gs in self.offers.items() for g in gs if self._untried(s, g)}
        return sdrl_encoding.program(start, self.goals, trans, untried, c.horizon, last_quality)

    def quality(self, plan: list) -> int:
        return sum(round(self.sdrl.scale * self.value(s, g)) for s, g in plan)

    def _solve(self, start: int, last_quality=None):
        self.stats["calls"] += 1
        found = sdrl_encoding.solve(self._facts(start, last_quality))
        return None if found is None else [(s, str(g)) for s, g in found]

    def best_plan(self, start: int):
        """The best plan found by asking for better ones until there is none (or ``ascend`` calls)."""
        plan = self._solve(start)
        for _ in range(self.sdrl.ascend):
            if plan is None:
                break
            better = self._solve(start, self.quality(plan))
            if better is None:
                break
            plan = better
        return plan

    def make_plan(self, start: int, improve: bool):
        if improve and self.last_plan:
            better = self._solve(start, self.quality(self.last_plan))
            if better is not None:
                self.stats["improved"] += 1
                return better
            self.stats["converged"] += 1
        return self.best_plan(start)

    # -- acting ----------------------------------------------------------------------------------
    def real_episode(self, episodes: int) -> EpisodeResult:
        self.plan, self.planned_now = [], False
        return super().real_episode(episodes)

    def choose(self, state: frozenset, offered: list, epsilon: float):
        s = self.sid(state)
        self.offers.setdefault(s, set()).update(str(g) for g in offered)
        if not self.plan or self.plan[0][0] != s:
            first = not self.planned_now
            plan = self.make_plan(s, improve=first)
            self.stats["replans"] += 0 if first else 1
            self.planned_now = True
            self.plan = list(plan or [])
            if first and plan:
                self.last_plan = list(plan)
        if self.plan and self.plan[0][0] == s:
            return _atom(self.plan.pop(0)[1])
        return offered[int(self.rng.integers(len(offered)))]

    def observe(self, t: Transition, reward: float, done: bool) -> None:
        s, g = self.sid(t.state), str(t.subgoal)
        s2 = self.sid(t.next_state)
        if t.success:
            self.trans[(s, g)] = s2
        else:
            self.fails[(s, g)] = self.fails.get((s, g), 0) + 1
        if not t.success or (self.plan and self.plan[0][0] != s2):
            self.plan = []  # the world did not do what the plan expected: replan from here
        self._r_learning(s, g, self._reward(t, done), s2, done)

    def _reward(self, t: Transition, done: bool) -> float:
        """Eq. (2) with SDRL's "learned" threshold, plus the goal bonus."""
        here = current_subgoal(t.state, self.domain.signature)
        sub = self.table.get(here, t.subgoal)
        r = sub.R if sub.t >= self.sdrl.learned else self.table.extrinsic(here, t.subgoal)
        return r + (self.config.goal_bonus if done else 0.0)

    def _r_learning(self, s: int, g: str, r: float, s2: int, done: bool) -> None:
        c = self.config.high
        best = lambda x: max((self.R.get((x, h), 0.0) for h in self.offers.get(x, ())), default=0.0)  # noqa: E731
        future = 0.0 if done else best(s2)
        was_greedy = self.R.get((s, g), 0.0) >= best(s) - 1e-9
        old = self.R.get((s, g), 0.0)
        self.R[(s, g)] = old + c.alpha * (r - self.rho + future - old)
        if was_greedy:
            self.rho += self.sdrl.beta * (r - self.rho + future - best(s))

    # -- checkpoints -----------------------------------------------------------------------------
    def to_json(self) -> dict:
        out = super().to_json()
        out["sdrl"] = {
            "ids": self.ids, "offers": {str(s): sorted(g) for s, g in self.offers.items()},
            "trans": [[s, g, s2] for (s, g), s2 in self.trans.items()], "fails": [[s, g, n] for (s, g), n in self.fails.items()],
            "R": [[s, g, v] for (s, g), v in self.R.items()], "rho": self.rho, "goals": sorted(self.goals),
            "last_plan": self.last_plan, "stats": self.stats,
        }
        return out

    def load(self, tensors: dict, state: dict) -> None:
        super().load(tensors, state)
        d = state["sdrl"]
        self.ids = dict(d["ids"])
        self.offers = {int(s): set(g) for s, g in d["offers"].items()}
        self.trans = {(s, g): s2 for s, g, s2 in d["trans"]}
        self.fails = {(s, g): n for s, g, n in d["fails"]}
        self.R = {(s, g): v for s, g, v in d["R"]}
        self.rho, self.goals = d["rho"], set(d["goals"])
        self.last_plan = [tuple(x) for x in d["last_plan"]]
        self.stats = dict(d["stats"])


@lru_cache(maxsize=None)
def _atom(text: str) -> Atom:
    from hilp.logic.asp import parse_atom

    return parse_atom(text)
