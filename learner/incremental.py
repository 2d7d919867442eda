"""The learner as the agent uses it (the paper's Algorithm 1): transitions in as they come, rules out.

    model = Model(signature)
    model.observe(transitions)      # buffer them; returns how many the current rules get wrong
    rules = model.update()          # refine where unexplained, retrain, return the current RuleFile

:meth:`Model.observe` replays new transitions through the current rules (the contract, by clingo)
and buffers them as examples, merged with identical ones already held. :meth:`Model.update` does
nothing while every transition since the last update was explained (Algorithm 1, line 18: refine
only on unexplained transitions); otherwise each target's learner keeps its candidates and their
coverage, adds coverage on the new worlds, retrains its weights on the buffer (in minibatches of
distinct examples, see :class:`hilp.learner.model.TrainSettings`), and refines from the most
general clause for positives its program misses and from its own clauses for negatives they
derive, for a bounded number of rounds.
"""

from __future__ import annotations

from typing import Iterable, Optional

from hilp.logic.check import next_state_ok, precondition_ok, predict
from hilp.logic.rulefile import RuleFile
from hilp.logic.signature import Signature
from hilp.logic.simulate import Simulator

from .examples import Target, TaskBuilder
from .induce import rule_file
from .target import Settings, TaskLearner, TaskResult


class Model:
    """An incrementally trained rule model over one signature."""

    def __init__(self, signature: Signature, settings: Settings = Settings()):
        self.signature = signature
        self.settings = settings
        self.builder = TaskBuilder(signature)
        self.learners: dict[Target, TaskLearner] = {}
        self.unexplained = 0  # transitions since the last update that the current rules got wrong
        self._rules = RuleFile()
        self._sim: Optional[Simulator] = None

    @property
    def transitions(self) -> int:
        return self.builder.count

    def rules(self) -> RuleFile:
        """The current rule file (empty before the first update)."""
        return self._rules

    def observe(self, transitions: Iterable) -> int:
        """Buffer ``transitions``; returns how many of them the current rules do not explain."""
        transitions = list(transitions)
        if not transitions:
            return 0
        sim = self._sim or Simulator(self._rules, self.signature)
        wrong = 0
        for t, p in zip(transitions, predict(sim, transitions)):
            if not precondition_ok(t, p) or (t.success and not next_state_ok(t, p, self.signature)):
                wrong += 1
        self.builder.add(transitions)
        self.unexplained += wrong
        return wrong

    def update(self, progress=None) -> RuleFile:
        """Refine and retrain where the buffered transitions are unexplained; the current rules."""
        if self.unexplained == 0:
            return self._rules
        for task in self.builder.ordered():
            if task.positive_weight() == 0:
                continue
            learner = self.learners.get(task.target)
            if learner is None:
                learner = self.learners[task.target] = TaskLearner(task, self.signature, self.settings)
            learner.learn(progress)
        self._rules = rule_file(self.results())
        self._sim = Simulator(self._rules, self.signature)
        self.unexplained = 0
        return self._rules

    def results(self) -> list[TaskResult]:
        out = []
        for task in self.builder.ordered():
            learner = self.learners.get(task.target)
            if learner is None:
                out.append(TaskResult(str(task.target), task.target.part, len(task), 0, 0, 0, 0, [], 0.0, "no positive example: no rule"))
            else:
                out.append(learner.result())
        return out
