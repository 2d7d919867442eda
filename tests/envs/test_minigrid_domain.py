"""The minigrid domain: labelling from seen cells only, the oracle, save/restore, the reference rules on every task."""

import json
import subprocess
import sys

import numpy as np
import pytest

pytest.importorskip("minigrid")

from hilp.agents.domains.minigrid import TASKS, MiniGridDomain, MiniGridSettings  # noqa: E402
from hilp.agents.record import record  # noqa: E402
from hilp.agents.solver import attempt  # noqa: E402
from hilp.logic.check import score  # noqa: E402
from hilp.logic.rulefile import load_rules  # noqa: E402
from hilp.logic.simulate import Simulator  # noqa: E402
from hilp.logic.terms import atom  # noqa: E402


def reach(domain, name):
    return attempt(domain, atom("reach", name), domain.oracle(), 1, domain.record_budget, np.random.default_rng(0)).transition


def test_objects_are_labelled_only_once_seen():
    d = MiniGridDomain("MiniGrid-DoorKey-8x8-v0")
    for seed in range(10):
        state = d.reset(seed=seed)
        u = d.u.inner
        named = {str(a.args[0]) for a in state if a.pred.startswith("is_")}
        for name, (obj, pos) in d.u.memory.objects(u).items():
            assert pos is None or d.u.memory.seen[pos]
        gx, gy = next((i, j) for i in range(u.grid.width) for j in range(u.grid.height) if (c := u.grid.get(i, j)) is not None and c.type == "goal")
        assert ("goal" in named) == bool(d.u.memory.seen[gx, gy])
        assert d.goal == frozenset({atom("reach", "goal")})


def test_locked_door_opens_only_with_the_key_of_its_colour():
    d = MiniGridDomain("MiniGrid-DoorKey-8x8-v0")
    d.reset(seed=0)
    assert not reach(d, "door_yellow").success  # no key in hand
    assert d.option_input(atom("reach", "door_yellow"))[-6] == 0.0  # the option reads that no key in hand opens it
    got = reach(d, "key_yellow")
    assert d.option_input(atom("reach", "door_yellow"))[-6] == 1.0 and d.option_input(atom("reach", "goal"))[-6] == 0.0
    b = MiniGridDomain("MiniGrid-BlockedUnlockPickup-v0")
    b.reset(seed=0)
    assert reach(b, "ball_blue").success and b.option_input(atom("reach", "door_green"))[-6] == 0.0  # a ball in hand opens nothing
    assert reach(b, "key_green").success and b.option_input(atom("reach", "door_green"))[-6] == 1.0
    assert got.success and atom("carrying", "key_yellow") in got.next_state
    opened = reach(d, "door_yellow")
    assert opened.success and atom("open", "door_yellow") in opened.next_state


def test_restore_puts_the_world_back_exactly():
    d = MiniGridDomain("MiniGrid-KeyCorridorS3R3-v0")
    d.reset(seed=4)
    saved, before = d.save(), d.state()
    rng = np.random.default_rng(0)
    actions = [int(a) for a in rng.integers(6, size=40)]
    for a in actions:
        d.step(a)
    after = (d.state(), d.u.inner.agent_pos, d.u.inner.step_count)
    d.restore(saved)
    assert d.state() == before
    for a in actions:
        d.step(a)
    assert (d.state(), d.u.inner.agent_pos, d.u.inner.step_count) == after


@pytest.mark.parametrize("world", TASKS)
def test_reference_rules_are_exact_on_a_recorded_log_of_every_task(world):
    d = MiniGridDomain(world)
    rules = load_rules(MiniGridDomain.rules_dir() / "reference.lp", d.signature)
    log = list(record(d, episodes=3, seed=1))
    assert any(t.success for t in log)
    # MultiRoom's doors are shut, never locked: whatever has been seen can be reached, so its logs
    # hold no failure (the trials toward the place the agent stood at were its only ones)
    assert world == "MiniGrid-MultiRoom-N4-S5-v1" or not all(t.success for t in log)
    got = score(Simulator(rules, d.signature), log)
    assert got.precondition_accuracy == 1.0 and got.next_state_accuracy == 1.0


def test_an_attempt_the_episode_limit_cuts_short_is_not_logged(monkeypatch):
    """With MultiRoom's limit at 20 steps the oracle's walks run into it: those attempts are no
    failures of their subgoals, so hilp record leaves them out and the reference stays exact."""
    import hilp.agents.record as recording
    from hilp.agents.solver import attempt as solve

    cut = []

    def spy(*args, **kwargs):
        att = solve(*args, **kwargs)
        cut.append(att.cut)
        return att

    monkeypatch.setattr(recording, "attempt", spy)
    d = MiniGridDomain("MiniGrid-MultiRoom-N4-S5-v1")
    d.u.inner.max_steps = 20
    log = list(recording.record(d, episodes=5, seed=0))
    assert sum(cut) >= 3 and len(log) == len(cut) - sum(cut)
    assert all(sum(t.steps for t in log if t.episode == e) <= 20 for e in range(5))
    rules = load_rules(MiniGridDomain.rules_dir() / "reference.lp", d.signature)
    got = score(Simulator(rules, d.signature), log)
    assert got.precondition_accuracy == 1.0 and got.next_state_accuracy == 1.0


def test_an_unknown_env_id_is_one_error_line(tmp_path):
    done = subprocess.run([sys.executable, "-m", "hilp", "record", "--env", "minigrid", "--world", "MiniGrid-NoSuchTask-v0", "-o", str(tmp_path / "x.jsonl")], capture_output=True, text=True)
    assert done.returncode == 2 and len(done.stderr.strip().splitlines()) == 1 and "MiniGrid-NoSuchTask-v0" in done.stderr


def test_without_minigrid_installed_env_minigrid_says_how_to_install_it(tmp_path):
    code = ("import sys; sys.modules['minigrid'] = None; from hilp.cli import main; "
            f"sys.exit(main(['record', '--env', 'minigrid', '--episodes', '1', '-o', {str(tmp_path / 'x.jsonl')!r}]))")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 2 and len(done.stderr.strip().splitlines()) == 1
    assert "pip install 'hilp[minigrid]'" in done.stderr


def test_hilp_imports_without_minigrid():
    code = "import sys; sys.modules['minigrid'] = None; import hilp.cli, hilp.envs, hilp.agents.domain as d; print('minigrid' in d.names())"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0 and done.stdout.strip() == "True", done.stderr


def test_an_episode_ends_when_minigrid_max_steps_are_spent():
    from hilp.agents.hdqn import HDQNAgent
    from hilp.agents.hierarchy import AgentConfig

    d = MiniGridDomain(TASKS[0])
    d.reset(seed=0)
    limit = d.u.inner.max_steps
    assert not d.truncated
    agent = HDQNAgent(d, AgentConfig(trials=3, t_max=10_000), seed=0)
    result = agent.episode(1)[0]
    # the episode stops at the step the limit runs out, inside a trial if need be: no step over it
    # (the four look-around turns of reset count against the limit, not in env_steps)
    assert result.success or d.truncated
    assert result.env_steps <= limit and result.high_steps < 10_000
    log = list(record(MiniGridDomain(TASKS[0]), episodes=2, seed=0))
    for ep in (0, 1):
        assert sum(t.steps for t in log if t.episode == ep) <= limit


def test_no_trial_of_an_attempt_runs_past_the_episode_limit():
    """K trials of an option that never succeeds stop where MiniGrid's max_steps are spent: the
    hierarchy gets the steps a flat agent gets, not a last attempt of K more budgets."""

    class Spin:
        reads_input = False

        def begin(self, subgoal, x):
            return True

        def act(self, x, rng, explore, epsilon):
            return 0  # turn left: never reaches anything

    d = MiniGridDomain("MiniGrid-MultiRoom-N4-S5-v1")  # max_steps 80, a trial's budget 40
    d.reset(seed=0)
    limit, spent = d.u.inner.max_steps, d.u.inner.step_count
    target = next(p for p in d.subgoals(d.state()))
    att = attempt(d, target, Spin(), 10, d.budget, np.random.default_rng(0))
    assert d.truncated and not att.transition.success and att.cut
    assert att.transition.steps == limit - spent  # 10 trials of 40 would have been 400
    assert len(att.trials) == 2 and att.trials[-1].steps == limit - spent - d.budget


def test_a_room_is_a_place_to_reach_and_look_around_in():
    """Standing in the door of DoorKey-8x8 (seed 0) the agent sees only ahead and not the goal;
    reach(room2) walks into the room beyond and turns once around there (4 more env steps in the
    trial), after which the goal is seen and connected. Neither the room the agent stands in nor a
    room seen whole (explored) is offered."""
    d = MiniGridDomain("MiniGrid-DoorKey-8x8-v0")
    d.reset(seed=0)
    assert reach(d, "key_yellow").success
    assert atom("carrying", "key_yellow") in d.state() and atom("reach", "key_yellow") not in d.subgoals(d.state())  # no trial toward what is in hand
    assert reach(d, "door_yellow").success
    state = d.state()
    assert atom("reach", "door_yellow") in state and atom("reach", "door_yellow") not in d.subgoals(state)  # not where it stands
    assert atom("connect", "door_yellow", "goal") not in state
    assert {atom("connect", "door_yellow", "room1"), atom("connect", "door_yellow", "room2")} <= state
    # the room left behind is seen whole, so it is no subgoal; the room beyond the door is one
    assert atom("explored", "room1") in state and atom("explored", "room2") not in state
    assert atom("reach", "room2") in d.subgoals(state) and atom("reach", "room1") not in d.subgoals(state)
    # the learned option sees a room as a target of its own kind, at its nearest seen cell
    from hilp.agents.domains.minigrid import _IMAGE, KINDS

    d.begin(atom("reach", "room2"))
    x = d.option_input(atom("reach", "room2"))
    assert x[_IMAGE + KINDS.index("room")] == 1.0 and x[-1] == 1.0 and abs(x[-5]) + abs(x[-4]) > 0
    before = d.looked
    t = reach(d, "room2")
    assert t.success and d.looked - before == 4 and t.steps >= 5  # one step at least into the room, then the turns
    assert d.achieved("room2") and not d.achieved("room1")
    state = d.state()
    assert atom("reach", "room2") in state and atom("connect", "room2", "goal") in state
    assert atom("connect", "room2", "room2") not in state
    assert atom("explored", "room2") in state and atom("reach", "room2") not in d.subgoals(state)
    # ... nor where only the known properties say so (the frontier's offer: no state, what was seen)
    assert atom("reach", "room2") not in d.subgoals(frozenset(), frozenset(a for a in state if a.pred in ("connect", "explored")))
    assert not reach(d, "room2").success  # already there: the oracle has nothing to do
    assert d.option_input(atom("reach", "room2"))[-1] == 0.0  # ... and the learned option cannot start
    assert reach(d, "goal").success and d.solved


def test_pretraining_trains_the_shared_option_on_reachable_subgoals():
    """--pretrain N: the option learns from about N low-level steps of trials toward subgoals it can
    reach (the last trial runs to its end), every env step counted (look-arounds too), progress
    reported as it goes, the same steps for the same seed."""
    from hilp.agents.domains.minigrid import MiniGridOptionConfig, MiniGridSettings

    def run(seed):
        d = MiniGridDomain("MiniGrid-DoorKey-5x5-v0", MiniGridSettings(option=MiniGridOptionConfig(learning_starts=32)))
        option = d.make_option(None, seed=0)
        seen = []
        n = d.pretrain(option, 300, seed=seed, progress=seen.append)
        return d, option, n, seen

    d, option, n, seen = run(0)
    assert 300 <= n < 300 + d.budget + 4
    assert option.steps + d.looked == n and option.updates > 0
    assert seen == sorted(seen) and seen[-1] == n and len(seen) > 1
    assert run(0)[2] == n
    assert d.pretrain(option, 0, seed=0) == 0


def test_pretraining_takes_turns_with_the_layouts_of_other_worlds(monkeypatch):
    """--minigrid-pretrain-worlds: the layouts of pre-training alternate between the run's world and
    the others named, all steps counted; a name that is not a MiniGrid id fails at construction."""
    from hilp.agents.domains.minigrid import MiniGridOptionConfig, MiniGridSettings
    from hilp.logic.errors import InputError

    worlds = []
    reset = MiniGridDomain.reset
    monkeypatch.setattr(MiniGridDomain, "reset", lambda self, seed: (worlds.append(self.world), reset(self, seed))[1])
    settings = MiniGridSettings(option=MiniGridOptionConfig(learning_starts=32), pretrain_worlds="MiniGrid-Empty-5x5-v0, MiniGrid-DoorKey-5x5-v0")
    d = MiniGridDomain("MiniGrid-DoorKey-5x5-v0", settings)
    option = d.make_option(None, seed=0)
    n = d.pretrain(option, 600, seed=0)
    assert 600 <= n < 600 + d.budget + 4 and option.steps > 0
    assert worlds[:4] == ["MiniGrid-DoorKey-5x5-v0", "MiniGrid-Empty-5x5-v0"] * 2  # the run's world named again is not doubled
    with pytest.raises(InputError, match="pretrain-worlds.*MiniGrid-Nope-v0"):
        MiniGridDomain("MiniGrid-DoorKey-5x5-v0", MiniGridSettings(pretrain_worlds="MiniGrid-Nope-v0"))


def test_pretraining_stops_where_nothing_can_be_tried(caplog):
    from hilp.agents.options import OptionConfig

    d = MiniGridDomain("MiniGrid-DoorKey-5x5-v0")
    d.subgoals = lambda state, known=frozenset(): []  # a world with nothing reachable, ever
    assert d.pretrain(d.make_option(OptionConfig(), seed=0), 300, seed=0) == 0
    assert "found nothing to try" in caplog.text


def test_the_option_is_built_from_the_domain_settings_not_the_room_defaults():
    from hilp.agents.domains.minigrid import MiniGridOptionConfig, MiniGridSettings
    from hilp.agents.options import OptionConfig

    option = MiniGridDomain("MiniGrid-DoorKey-5x5-v0").make_option(OptionConfig(), seed=0)
    assert option.config == MiniGridOptionConfig() and option.q.net[0].out_features == MiniGridOptionConfig.hidden != OptionConfig.hidden
    small = MiniGridDomain("MiniGrid-DoorKey-5x5-v0", MiniGridSettings(option=MiniGridOptionConfig(hidden=16))).make_option(OptionConfig(), seed=0)
    assert small.q.net[0].out_features == 16


def _facing_the_locked_door(d, seed=0):
    """The agent in front of DoorKey-8x8's locked door (seed ``seed``), the key in hand."""
    from hilp.envs.minigrid.oracle import plan

    d.reset(seed=seed)
    assert reach(d, "key_yellow").success
    actions = plan(d.u.inner, d.u.memory, "door_yellow")
    toggle = d.u.inner.actions.toggle
    assert actions and toggle in actions
    d.begin(atom("reach", "door_yellow"))
    for a in actions[:actions.index(toggle)]:
        d.step(a)
    assert d._facing_locked_target()


def test_toggling_the_locked_target_door_without_its_key_blocks_the_trial():
    """A trial toward a locked door ends blocked on a toggle that leaves it locked (no retry can
    open it from the same world); with the key in hand the same toggle opens it."""
    d = MiniGridDomain("MiniGrid-DoorKey-8x8-v0")
    _facing_the_locked_door(d)
    opened = d.step(d.u.inner.actions.toggle)
    assert not opened.blocked and not opened.ended and not d._facing_locked_target()
    _facing_the_locked_door(d)
    d.u.inner.carrying = None  # the key gone from the hand
    forward = d.step(d.u.inner.actions.forward)  # into the locked door: nothing happens, no block
    assert not forward.blocked and not forward.ended
    step = d.step(d.u.inner.actions.toggle)
    assert step.blocked and step.ended and not step.success


def test_shaping_telescopes_to_the_distance_gained():
    """The shaping term is potential-based: over a trial it sums to ``shaping`` times the grid
    distance gained toward the target (turns gain nothing); none on the step that reaches it,
    none with ``shaping = 0``."""
    from hilp.agents.domains.minigrid import MiniGridSettings
    from hilp.envs.minigrid.oracle import plan

    for shaping in (0.5, 0.0):
        d = MiniGridDomain("MiniGrid-DoorKey-8x8-v0", MiniGridSettings(shaping=shaping))
        for seed in range(5):
            d.reset(seed=seed)
            d.begin(atom("reach", "key_yellow"))
            start = d._target_distance()
            actions = plan(d.u.inner, d.u.memory, "key_yellow")
            steps = [d.step(a) for a in actions]
            assert steps[-1].success and steps[-1].shaping == 0.0
            turns = (d.u.inner.actions.left, d.u.inner.actions.right)
            assert all(s.shaping == 0.0 for a, s in zip(actions, steps) if a in turns)
            assert sum(s.shaping for s in steps[:-1]) == pytest.approx(shaping * (start - 1))
            assert shaping == 0.0 or any(s.shaping > 0 for s in steps)


def test_a_learning_trial_adds_the_shaping_to_the_option_reward():
    """run_trial with learn: the option learns η on the step that reaches the subgoal, the
    environment's reward plus the domain's shaping on every other."""
    from hilp.agents.solver import run_trial

    d = MiniGridDomain("MiniGrid-DoorKey-8x8-v0")
    option = d.make_option(None, seed=0)
    seen, rewards = [], []
    step = d.step
    d.step = lambda a: seen.append(step(a)) or seen[-1]
    observe = option.observe
    option.observe = lambda x, a, r, *rest: rewards.append(r) or observe(x, a, r, *rest)
    d.reset(seed=1)
    run_trial(d, atom("reach", "key_yellow"), option, d.budget, np.random.default_rng(0), learn=True)
    assert len(rewards) == len(seen) > 0 and any(s.shaping for s in seen)
    assert rewards == [option.eta if s.success else s.reward + s.shaping for s in seen]


def test_a_full_hand_counts_as_steps_from_an_object_to_pick_up():
    """MiniGrid picks up only with an empty hand: toward a key with a ball in hand the shaping
    distance is ``hand`` more than the grid distance, so the drop that frees the hand earns
    ``shaping × hand``; toward a door the hand does not count."""

    for hand in (2, 3, 0):
        d = MiniGridDomain("MiniGrid-BlockedUnlockPickup-v0", MiniGridSettings(hand=hand))
        d.reset(seed=0)
        assert reach(d, "ball_blue").success
        d.begin(atom("reach", "key_green"))
        (kx, ky), (ax, ay) = d.u.memory.objects(d.u.inner)["key_green"][1], d.u.inner.agent_pos
        assert d._target_distance() == abs(kx - ax) + abs(ky - ay) + hand
        drop = d.step(d.u.inner.actions.drop)
        assert d.u.inner.carrying is None and drop.shaping == d.settings.shaping * hand
    assert reach(d, "ball_blue").success
    d.begin(atom("reach", "door_green"))
    (x, y), (ax, ay) = d.u.memory.objects(d.u.inner)["door_green"][1], d.u.inner.agent_pos
    assert d._target_distance() == abs(x - ax) + abs(y - ay)


def test_hilp_train_on_doorkey_8x8_writes_the_usual_outputs(tmp_path):
    """The issue's command, `hilp train --env minigrid --world MiniGrid-DoorKey-8x8-v0 --agent ilp
    --episodes N --out DIR`, with the learned option (the default), shortened: the run folder a run
    of any domain has, naming MiniGrid's world and rules in MiniGrid's signature."""
    from hilp.cli import main
    from hilp.logic.resources import shipped
    from hilp.logic.rulefile import load_rules
    from hilp.logic.signature import Signature

    out = tmp_path / "run"
    argv = ["train", "--env", "minigrid", "--world", "MiniGrid-DoorKey-8x8-v0", "--agent", "ilp", "--episodes", "2",
            "--trials", "1", "--t-max", "4", "--seed", "0", "--out", str(out), "--no-progress"]
    assert main(argv) == 0
    for name in ("config.json", "rules.lp", "metrics.csv", "episodes.csv", "curve.png", "transitions.jsonl"):
        assert (out / name).is_file(), name
    config = json.loads((out / "config.json").read_text())
    assert config["env"] == "minigrid" and config["world"] == "MiniGrid-DoorKey-8x8-v0" and config["option"] == "learned"
    load_rules(out / "rules.lp", Signature.from_file(shipped("minigrid", "signature.lp")))  # clingo loads it in the signature's terms
    assert sum(1 for _ in (out / "episodes.csv").open()) == 3  # a header and the two real episodes
    assert list(out.glob("checkpoint*"))
