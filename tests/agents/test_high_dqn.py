"""The high level's DQN variant: learns values on a small symbolic MDP, checkpoints, runs in hilp train."""

import numpy as np
import torch

from hilp.agents.high_dqn import DeepQ, hashed
from hilp.agents.high_level import HighLevelConfig
from hilp.logic.asp import parse_atom
from hilp.logic.resources import shipped
from hilp.logic.signature import Signature

SIG = Signature.from_file(shipped("room", "signature.lp"))


def state(room, *events):
    return frozenset(parse_atom(a) for a in (f"reach_room({room})", *events))


def test_hashed_features_are_stable_and_bounded():
    assert hashed(["reach_room(3)", "has_key_color(red)"], 64) == hashed(["has_key_color(red)", "reach_room(3)"], 64)
    assert all(0 <= i < 64 for i in hashed([f"visited({i})" for i in range(50)], 64))


def test_learns_which_subgoal_leads_to_reward():
    # From room 1, reach_room(2) pays 1 and ends; reach_room(3) pays 0 and leads back to room 1.
    q = DeepQ(SIG, HighLevelConfig(gamma=0.9), seed=0)
    good, bad = parse_atom("reach_room(2)"), parse_atom("reach_room(3)")
    s1 = state(1)
    for _ in range(400):
        q.update(s1, good, 1.0, state(2), [], True)
        q.update(s1, bad, 0.0, s1, [good, bad], False)
    v = q.values(s1, [good, bad])
    assert v[0] > 0.8 and v[1] > 0.5 and v[0] > v[1]
    assert q.greedy(s1, [good, bad], np.random.default_rng(0)) == good


def test_checkpoint_round_trip(tmp_path):
    a = DeepQ(SIG, seed=1)
    g = parse_atom("reach_room(2)")
    for _ in range(20):
        a.update(state(1), g, 1.0, state(2), [], True)
    torch.save(a.state_dict(), tmp_path / "q.pt")
    b = DeepQ(SIG, seed=2)
    b.load_state_dict(torch.load(tmp_path / "q.pt", weights_only=True))
    b.load_json(a.to_json())
    assert np.allclose(a.values(state(1), [g]), b.values(state(1), [g]))
    a.update(state(1), g, 0.0, state(2), [], True)
    b.update(state(1), g, 0.0, state(2), [], True)
    assert np.allclose(a.values(state(1), [g]), b.values(state(1), [g]))


def test_hilp_train_with_dqn_high_level(cli, tmp_path, locked_map):
    out = tmp_path / "run"
    rc, text, err = cli("train", "--env", "room", "--map", str(locked_map), "--agent", "hdqn", "--episodes", "3", "--seed", "0", "--out", str(out), "--no-progress", "--high-kind", "dqn")
    assert rc == 0, err
    assert (out / "metrics.csv").read_text().count("\n") >= 4
    rc, _, err = cli("train", "--env", "room", "--map", str(locked_map), "--agent", "hdqn", "--episodes", "1", "--out", str(tmp_path / "bad"), "--high-kind", "deep")
    assert rc == 2 and "--high-kind must be tabular or dqn" in err
