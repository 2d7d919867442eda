from hilp.agents.subtasks import RewardConfig, SubtaskTable

CFG = RewardConfig(xi0=1.0, xi1=20.0, max_tries=3, mature=0.9, window=4)


def test_untried_subtask_is_immature():
    table = SubtaskTable(CFG)
    assert table.extrinsic("reach_room(1)", "reach_room(2)") == -1.0


def test_mature_subtask_earns_its_mean_return():
    table = SubtaskTable(CFG)
    table.record("a", "b", [True], success_reward=-3.0)
    table.record("a", "b", [True], success_reward=-5.0)
    assert table.get("a", "b").t == 1.0
    assert table.extrinsic("a", "b") == -4.0


def test_immature_until_more_than_n_tries_then_unlearnable():
    table = SubtaskTable(CFG)
    for i in range(CFG.max_tries):
        table.record("a", "b", [False, False])
        assert table.extrinsic("a", "b") == -CFG.xi0, i
    table.record("a", "b", [False, False])
    assert table.get("a", "b").n == CFG.max_tries + 1
    assert table.extrinsic("a", "b") == -CFG.xi1


def test_success_rate_counts_trials_over_a_recent_window():
    table = SubtaskTable(CFG)
    table.record("a", "b", [False, False, False, True], success_reward=-2.0)
    s = table.get("a", "b")
    assert (s.n, s.trials, s.t) == (1, 4, 0.25)
    table.record("a", "b", [True], success_reward=-2.0)
    table.record("a", "b", [True], success_reward=-2.0)
    assert table.get("a", "b").t == 0.75  # the window of four holds F, T, T, T
    assert table.extrinsic("a", "b") == -CFG.xi0  # 0.75 ≤ 0.9 and n = 3 ≤ N


def test_pairs_are_kept_apart_and_round_trip_through_json():
    table = SubtaskTable(CFG)
    table.record("a", "b", [True], success_reward=-1.0)
    table.record("b", "a", [False])
    copy = SubtaskTable(CFG)
    copy.load_json(table.to_json())
    assert copy.extrinsic("a", "b") == -1.0 and copy.get("b", "a").t == 0.0
    assert copy.success_rate() == table.success_rate() == 0.5
