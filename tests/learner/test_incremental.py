"""The agent's incremental model: buffers transitions, refines only when they are unexplained."""

from hilp.learner import Model, Settings
from hilp.logic.check import score
from hilp.logic.simulate import Simulator


def test_model_learns_incrementally_and_skips_updates_when_everything_is_explained(room):
    model = Model(room.sig, Settings(seed=0))
    assert model.rules().precondition == ()
    log = room.generate(700, seed=11)
    assert model.observe(log[:100]) > 0  # the empty model explains no success
    model.update()
    model.observe(log[100:])
    rules = model.update()
    report = score(Simulator(rules, room.sig), room.generate(400, seed=12))
    assert (report.precondition_accuracy, report.next_state_accuracy) == (1.0, 1.0)
    explained = room.generate(100, seed=13)
    assert model.observe(explained) == 0
    assert model.update() is rules  # nothing unexplained: no retraining
    assert model.transitions == 800
