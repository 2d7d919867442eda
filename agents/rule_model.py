"""The agent's symbolic transition model: a rule file learned by ``hilp.learner``, run by ``hilp.logic``.

This is the one file that ties the ``ilp`` agent to the learner (Algorithm 1, lines 17–18 and
27–28). It keeps the buffer B of real transitions (distinct ones, with counts), checks each new one
against the current rules with the clingo simulator, and when some transition is unexplained
(the rules get its success or its next state wrong) it re-learns the rule file from the buffer
with :func:`hilp.learner.induce.induce` — whose refinement search starts from the most general
clauses for missed positives and from the program's own clauses for derived negatives, the paper's
refinement-on-unexplained (Appendix A). Re-learning only when something is unexplained keeps the
cost to a handful of fits per run. A success the rules call unachievable (something they do not
know yet, such as the first lock opened) triggers a fit after ``min_gap`` real episodes; other
unexplained transitions alone — failures, often an immature option failing where the rules say
the subgoal is achievable, which no rule can explain, but also a lock the rules wrongly let
through; successes whose next state the rules get wrong, often a side effect no rule of the
signature can say (robot navigation's robot visiting a circle on its way to another: until this
rule every such success refit the model at once, 52 fits in 116 episodes of test1, seed 1, about
20 s each) — after a gap that starts at
``min_gap`` and doubles, up to ``refit_gap``, each time such a fit leaves the clauses as they were
(modulo variable names and body order; the weights and coverage in the comments are renewed either
way); a fit that changes a clause starts the gap again. (Until the comments stopped counting as a
change, the model was re-learnt after nearly every real episode while failures stayed unexplained:
robot navigation's test1, seed 0, 142 fits in 150 episodes, about 20 s an episode.) A failure from
a state in which the same subgoal has succeeded is left out of what the learner sees
(:meth:`RuleModel.training_set`).

Predictions (:meth:`RuleModel.predict`) always come from the current ``.lp`` rules through
:class:`hilp.logic.simulate.Simulator` — never from a Python copy of the dynamics — and are cached
per rule file. A model started from a given file (``--rules``, transfer) keeps it as long as it
explains what happens; once it does not, it is re-learned from the buffer like any other. Its text
(:attr:`RuleModel.text`, what ``DIR/rules.lp`` holds) keeps the start file's writing: every
clause still in the rules is printed as that file wrote it — its lines, the comments above it, in
its order — and learned clauses follow (:func:`hilp.logic.rulefile.render_keeping`).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from typing import Iterable, Optional

from hilp.logic.check import next_state_ok, precondition_ok
from hilp.logic.fileio import atomic_write_text
from hilp.logic.rulefile import RuleFile, compare_rules, render, render_keeping, rules_from_text, source_blocks
from hilp.logic.signature import Signature
from hilp.logic.simulate import Prediction, Query, Simulator
from hilp.logic.transitions import Transition, transition_from_json
from hilp.logic.errors import Where

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class ModelConfig:
    min_gap: int = 1  # real episodes between re-learnings when a success is unexplained
    refit_gap: int = 25  # most real episodes between re-learnings when only failures are unexplained (the gap starts at min_gap and doubles while re-learning leaves rules.lp as it was)
    max_buffer: int = 5000  # distinct transitions kept in the model's buffer B (oldest dropped first)
    tolerance: float = 0.05  # a precondition clause drops a literal whose only use is to exclude failures weighing at most this share of its positives (hilp.learner Settings.tolerance)


def learn_rules(transitions: list, signature: Signature, seed: int, tolerance: float = 0.0) -> RuleFile:
    """The learner's rule file for ``transitions`` (the adapter's one call into ``hilp.learner``)."""
    from hilp.learner.induce import Settings, induce
    from hilp.learner.target import OPTION_FAILURES

    return induce(transitions, signature, Settings(seed=seed, tolerance=tolerance, failure_floor=OPTION_FAILURES)).rules


class RuleModel:
    """B, the current rules and their simulator; re-learned when a transition is unexplained."""

    def __init__(self, signature: Signature, rules: Optional[RuleFile] = None, config: ModelConfig = ModelConfig(), seed: int = 0,
                 start_text: Optional[str] = None, ignore: frozenset = frozenset()):
        self.signature = signature
        self.ignore = frozenset(ignore)  # event predicates that do not tell states apart for the precondition (the high level's)
        self.start_text = start_text  # the text of the file ``rules`` was read from, whose writing the model's text keeps
        self.start_scripts = rules is not None and bool(rules.scripts)  # it was read with --allow-scripts
        self.config = config
        self.seed = seed
        self.counts: dict = {}  # Transition (without episode/env/line) -> how many times seen
        self.pending = 0  # unexplained transitions since the last fit
        self.pending_successes = 0  # of which successes the rules call unachievable (something they do not know yet)
        self.fits = 0
        self.last_fit_episode = -(10**9)
        self.failure_gap = config.min_gap  # real episodes a fit for unexplained failures alone waits now
        self._set_rules(rules if rules is not None else RuleFile())

    def _set_rules(self, rules: RuleFile, text: Optional[str] = None) -> None:
        self.rules = rules
        if text is None:  # as learned, with the learner's comments; clauses of the start file as it wrote them
            text = render(rules) if self.start_text is None else render_keeping(self.start_text, rules, path=rules.path, allow_scripts=self.start_scripts)
        self.text = text
        self.simulator = Simulator(rules, self.signature)
        self._cache: dict = {}

    @property
    def n_rules(self) -> int:
        return len(self.rules.precondition) + len(self.rules.effect)

    # -- Algorithm 1, lines 17-18 and 27-28 ------------------------------------------------------
    def add(self, transitions: Iterable[Transition]) -> int:
        """Store real transitions in B; returns how many of the new distinct ones are unexplained."""
        new = []
        for t in transitions:
            key = Transition(t.state, t.subgoal, t.next_state, t.success)
            if key in self.counts:
                self.counts[key] += 1
            else:
                self.counts[key] = 1
                new.append(key)
        while len(self.counts) > self.config.max_buffer:
            self.counts.pop(next(iter(self.counts)))
        bad = self.misjudged(new)
        self.pending += len(bad)
        self.pending_successes += sum(1 for t, p in bad if t.success and not precondition_ok(t, p))
        return len(bad)

    def explains(self, t: Transition) -> bool:
        return self._explained(t, self.simulator.simulate(t.state, t.subgoal, t.next_state))

    def unexplained(self, transitions: Iterable[Transition]) -> list:
        """The transitions the rules get wrong, asked of the simulator as one batch (one grounding)."""
        return [t for t, _ in self.misjudged(transitions)]

    def misjudged(self, transitions: Iterable[Transition]) -> list:
        """(transition, prediction) of each transition the rules get wrong (one batch)."""
        transitions = list(transitions)
        predictions = self.simulator.simulate_batch([Query(t.state, t.subgoal, t.next_state) for t in transitions])
        return [(t, p) for t, p in zip(transitions, predictions) if not self._explained(t, p)]

    def _explained(self, t: Transition, p: Prediction) -> bool:
        return precondition_ok(t, p) and (not t.success or next_state_ok(t, p, self.signature))

    def update(self, episode: int) -> bool:
        """Re-learn the rules from B if something is unexplained; True when the rules changed."""
        gap = episode - self.last_fit_episode
        due = (self.pending_successes and gap >= self.config.min_gap) or (self.pending and gap >= self.failure_gap)
        if not due:
            return False
        transitions = self.training_set()
        if not any(t.success for t in transitions):
            return False
        rules = learn_rules(transitions, self.signature, self.seed + self.fits, self.config.tolerance)
        self.fits += 1
        self.last_fit_episode = episode
        # The clauses, modulo variable names and body order: the learner's comments (weights,
        # coverage counts) change with every fit, and a refit that only renews them has changed
        # nothing the simulator says.
        changed = any(a or b for a, b, _ in compare_rules(self.rules, rules).values())
        if changed or render(rules) != render(self.rules):
            self._set_rules(rules)  # the comments of the latest fit
        if changed:
            self.failure_gap = self.config.min_gap
        else:
            self.failure_gap = min(2 * max(self.failure_gap, 1), self.config.refit_gap)
        bad = self.unexplained(self.counts)
        self.pending, self.pending_successes = len(bad), 0
        log.info("rule model fit %d: %d rules, %d of %d distinct transitions unexplained", self.fits, self.n_rules, self.pending, len(self.counts))
        return changed

    def training_set(self) -> list:
        """B as the learner sees it: each distinct transition as often as seen (at most 20 times),
        less the failures of a subgoal from a state in which the same subgoal has succeeded: the
        same events (those the high level ignores aside), and the failure's state knows every
        property the success's state knew (the agent adds the properties it has seen on the map,
        which grow from episode to episode; they do not change). The precondition is a function of the
        symbolic state (Section 4.1), so one success shows it holds there, and a failure there is
        the option's, not the world's: counted as a negative, an immature option's failures at a
        lock it has opened outweigh the openings and the learner drops the lock's clause. With a
        negated property in a rule, a failure that knows a property the success did not know may
        be the world's; such a failure is left out all the same."""
        achieved: dict = {}
        for t in self.counts:
            if t.success:
                key, props = self._split(t)
                achieved.setdefault(key, []).append(props)

        def kept(t: Transition) -> bool:
            if t.success:
                return True
            key, props = self._split(t)
            return not any(seen <= props for seen in achieved.get(key, ()))

        return [t for t, n in self.counts.items() if kept(t) for _ in range(min(n, 20))]

    def _split(self, t: Transition) -> tuple:
        """((the state's other atoms, the subgoal), the state's properties), the ignored events left out."""
        props = frozenset(a for a in t.state if self.signature.role_of(a) == "property")
        return (frozenset(a for a in t.state if a.pred not in self.ignore and a not in props), t.subgoal), props

    # -- model episodes --------------------------------------------------------------------------
    def predict(self, state: frozenset, subgoal) -> Prediction:
        """What the ``.lp`` rules say of attempting ``subgoal`` in ``state`` (clingo, cached)."""
        key = (state, subgoal)
        p = self._cache.get(key)
        if p is None:
            p = self._cache[key] = self.simulator.simulate(state, subgoal)
            if len(self._cache) > 100000:
                self._cache.clear()
        return p

    def predict_many(self, state: frozenset, subgoals: list) -> list:
        """Predictions for several subgoals from one state: one batch of the simulator, whose one
        grounding serves every node of a search (:func:`hilp.agents.explore.search`)."""
        todo = [g for g in subgoals if (state, g) not in self._cache]
        if todo:
            for g, p in zip(todo, self.simulator.simulate_batch([Query(state, g) for g in todo])):
                self._cache[(state, g)] = p
        return [self._cache[(state, g)] for g in subgoals]

    def export(self, path, header: str = "") -> None:
        atomic_write_text(path, header + self.text)

    # -- checkpoints -----------------------------------------------------------------------------
    def to_json(self) -> dict:
        return {
            "rules": self.text,
            "start_text": self.start_text,
            "buffer": [[t.to_json(), n] for t, n in self.counts.items()],
            "pending": self.pending,
            "pending_successes": self.pending_successes,
            "fits": self.fits,
            "last_fit_episode": self.last_fit_episode,
            "failure_gap": self.failure_gap,
        }

    def load_json(self, d: dict) -> None:
        start = d.get("start_text")
        if start is not None:
            if not isinstance(start, str):
                raise ValueError("start_text must be a string")
            source_blocks(start, "<checkpoint start file>")  # read as any rule file: no scripts, no #include
        self.start_text, self.start_scripts = start, False
        self._set_rules(rules_from_text(d["rules"], self.signature, "<checkpoint rules>"), d["rules"])
        self.counts = {transition_from_json(obj, self.signature, Where("<checkpoint>")): n for obj, n in d["buffer"]}
        self.pending, self.pending_successes = d["pending"], d["pending_successes"]
        self.fits, self.last_fit_episode = d["fits"], d["last_fit_episode"]
        self.failure_gap = int(d.get("failure_gap", self.config.refit_gap))  # checkpoints before the doubling gap waited refit_gap
