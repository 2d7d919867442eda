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

Exploration uses the rules: in a real episode an ε-draw is among the subgoals on offer that the
current rules predict achievable (all of them while there are no rules, or none is predicted),
except for a share ``try_unpredicted`` of draws among all the subgoals on offer, so that what the
rules do not know yet (a first lock opened) still gets tried. The greedy choice is over every
subgoal on offer, as for ``hdqn``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

from hilp.logic.rulefile import RuleFile
from hilp.logic.transitions import current_subgoal

from .hierarchy import AgentConfig, EpisodeResult, Hierarchy
from .rule_model import ModelConfig, RuleModel


@dataclass(frozen=True)
class ILPConfig:
    model_episodes: int = 4  # episodes in the learned model after each real episode (Algorithm 1 alternates 1:1)
    try_unpredicted: float = 0.2  # share of real exploratory draws among subgoals the rules call unachievable
    model: ModelConfig = ModelConfig()


class ILPAgent(Hierarchy):
    """Algorithm 1: real episodes, a rule model learned from them, model episodes in its rules."""

    name = "ilp"

    def __init__(self, domain, config: AgentConfig = AgentConfig(), seed: int = 0, ilp: ILPConfig = ILPConfig(), rules: Optional[RuleFile] = None):
        super().__init__(domain, config, seed)
        self.ilp = ilp
        self.model = RuleModel(domain.signature, rules, ilp.model, seed)
        self.model_episodes_played = 0

    def episode(self, episodes: int) -> list:
        real = self.real_episode(episodes)
        self.model.add(real.transitions)
        self.model.update(self.real_episodes)
        out = [real]
        if self.model.n_rules:
            for _ in range(self.ilp.model_episodes):
                out.append(self.model_episode(episodes))
        return out

    def choose(self, state: frozenset, offered: list, epsilon: float):
        if self.model.n_rules and self.rng.random() < epsilon:
            if self.rng.random() >= self.ilp.try_unpredicted:
                feasible = [g for g, p in zip(offered, self.model.predict_many(state, offered)) if p.success]
                if feasible:
                    offered = feasible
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
            offered = d.offered(state)
            p = self.q.act(state, offered, eps, self.rng)
            here = current_subgoal(state, d.signature)
            pred = self.model.predict(state, p)
            done = goal in pred.next_state
            beyond = pred.success and current_subgoal(pred.next_state, d.signature) not in self.reached
            r = self.table.extrinsic(here, p)
            if not pred.success:
                r = min(r, -c.reward.xi0)
            r += c.goal_bonus if done else 0.0
            self.q.update(state, p, r, pred.next_state, [] if done else d.offered(pred.next_state), done)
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

    @property
    def n_rules(self) -> int:
        return self.model.n_rules

    def to_json(self) -> dict:
        out = super().to_json()
        out["model"] = self.model.to_json()
        out["model_episodes_played"] = self.model_episodes_played
        return out

    def load(self, tensors: dict, state: dict) -> None:
        super().load(tensors, state)
        self.model.load_json(state["model"])
        self.model_episodes_played = state["model_episodes_played"]
