"""The torch weights and the crisp program, on small hand-made coverage matrices."""

from dataclasses import replace

import numpy as np
import torch
from hypothesis import given, settings
from hypothesis import strategies as st

from hilp.learner.extract import distinct_columns, extract, simplicity
from hilp.learner.model import TrainSettings, compress, fit, loss, loss_and_grad, program
from hilp.logic.parse import parse_program


def clauses(text):
    return list(parse_program("#program precondition.\n" + text, "<t>").parts["precondition"])


@settings(max_examples=40, deadline=None)
@given(st.lists(st.tuples(st.lists(st.booleans(), min_size=3, max_size=3), st.booleans(), st.integers(1, 5)), min_size=1, max_size=30))
def test_compress_keeps_the_weight_of_every_row_and_label(rows):
    m = np.array([r for r, _, _ in rows], dtype=bool)
    y = np.array([int(l) for _, l, _ in rows], dtype=np.int8)
    w = np.array([float(c) for _, _, c in rows])
    cm, cy, cw = compress(m, y, w)
    assert cw.sum() == w.sum()
    for row, label in {(tuple(r), int(l)) for r, l, _ in rows}:
        want = sum(c for r, l, c in rows if tuple(r) == row and int(l) == label)
        got = cw[[tuple(x) == row and lab == label for x, lab in zip(cm.tolist(), cy.tolist())]].sum()
        assert got == want


@settings(max_examples=200, deadline=None)
@given(st.integers(1, 40), st.integers(1, 9), st.integers(1, 4), st.integers(1, 3), st.sampled_from([1.0, 0.3, 0.05]), st.booleans(), st.integers(0, 2**31 - 1))
def test_the_hand_derived_gradient_is_autograds(n, c, slots, restarts, tau, per_restart, seed):
    """fit's step (loss_and_grad) gives the loss and gradient that torch's autograd gives for the
    same loss, also where a slot is one-hot on a clause (a valuation of 1) or every row is alike,
    with one sparsity or one per restart (the priced restarts).
    In float64: in float32 a valuation of 0.99999 leaves 1 − q with a relative rounding error near
    1 %, which the two ways of summing the matrix product round differently."""
    g = torch.Generator().manual_seed(seed)
    m = (torch.rand(n, c, generator=g) < 0.4).double()
    m[0] = 1.0
    y = (torch.rand(n, generator=g) < 0.5).double()
    w = torch.rand(n, generator=g).double() * 3 + 0.1
    logits = torch.randn(restarts, slots, c + 1, generator=g).double() * 3
    logits[0, 0, 0] = 60.0
    auto = logits.clone().requires_grad_()
    sparsity = torch.linspace(0.002, 0.05, restarts, dtype=torch.float64) if per_restart else 0.002
    want = loss(auto, m, y, w, tau, 0.03, sparsity)
    want.sum().backward()
    got, grad = loss_and_grad(logits, m, y, w, tau, 0.03, sparsity)
    assert torch.allclose(got, want.detach(), atol=1e-9)
    assert torch.allclose(grad, auto.grad, atol=1e-9 + 1e-6 * float(auto.grad.abs().max()))
    assert torch.equal(loss_and_grad(logits, m, y, w, tau, 0.03, sparsity, value=False)[1], grad)  # fit's step


def test_weights_pick_the_two_clauses_that_explain_the_data():
    # columns: a (first half of the positives), b (second half), c (everything, also negatives)
    m = np.array([[1, 0, 1], [1, 0, 1], [0, 1, 1], [0, 1, 1], [0, 0, 1], [0, 0, 1]], dtype=bool)
    y = np.array([1, 1, 1, 1, 0, 0], dtype=np.int8)
    w = np.ones(6)
    best = fit(m.astype(np.float32), y, w, slots=3, seed=0)[0]
    cs = clauses("g(Y) :- cur_act(X,Y), a(Y).\ng(Y) :- cur_act(X,Y), b(Y).\ng(Y) :- cur_act(X,Y).\n")
    assert program(best.weights) == [0, 1] and best.errors == 0.0
    chosen, pruned = extract(m, y, w, cs, program(best.weights), best.weights)
    assert sorted(str(ch.clause) for ch in chosen) == sorted(str(c) for c in cs[:2]) and pruned == 0
    assert [ch.negatives for ch in chosen] == [0.0, 0.0]
    assert all(ch.weight > 0.9 for ch in chosen)  # the trained model's weights, near one-hot


def test_every_slot_settles_near_one_hot_and_restarts_come_best_first():
    rng = np.random.default_rng(0)
    m = rng.random((40, 8)) < 0.3
    y = (m[:, 0] | m[:, 3]).astype(np.int8)
    fits = fit(m.astype(np.float32), y, np.ones(40), slots=4, seed=1)
    assert [f.errors for f in fits] == sorted(f.errors for f in fits) and fits[0].errors == 0.0
    assert (fits[0].weights.max(axis=1) > 0.9).all()


def test_prune_drops_only_clauses_whose_removal_costs_nothing_and_counts_them():
    m = np.array([[1, 1, 0], [1, 0, 0], [0, 0, 1], [0, 0, 0]], dtype=bool)
    y = np.array([1, 1, 0, 0], dtype=np.int8)
    cs = clauses("g(Y) :- cur_act(X,Y), a(Y).\ng(Y) :- cur_act(X,Y), b(Y).\ng(Y) :- cur_act(X,Y), c(Y).\n")
    chosen, pruned = extract(m, y, np.ones(4), cs, [0, 1, 2])
    assert [str(ch.clause) for ch in chosen] == [str(cs[0])] and pruned == 2


def test_training_prefers_one_general_clause_to_two_specific_ones_that_say_the_same():
    # columns: a(Y), b(X) / a(Y), c(X) / a(Y): the third alone explains what the first two do
    m = np.array([[1, 0, 1], [0, 1, 1], [0, 0, 0]], dtype=bool)
    y = np.array([1, 1, 0], dtype=np.int8)
    best = fit(m.astype(np.float32), y, np.ones(3), slots=3, seed=0)[0]
    assert program(best.weights) == [2]


def test_equal_columns_are_shown_as_their_simplest_clause():
    cs = clauses("g(Y) :- cur_act(X,Y), l(X,Y,C), l(Y,X,C), X != Y.\ng(Y) :- cur_act(X,Y), l(Y,X,C).\ng(Y) :- cur_act(X,Y), l(X,Y,C).\n")
    m = np.array([[1, 1, 1], [0, 0, 0]], dtype=bool)
    (j,) = distinct_columns(m, cs)
    assert str(cs[j]) == "g(Y) :- cur_act(X,Y), l(X,Y,C)."
    assert simplicity(cs[2]) < simplicity(cs[0])


def test_the_priced_restarts_say_the_general_clause_the_others_its_special_cases():
    """Column a derives all 20 positives and 2 negatives; b and c split the positives and derive
    one negative between them. With a clause price (TrainSettings.price) the second half of the
    restarts pay for each clause held and say a alone; the first half say b and c (one error
    fewer), as every restart does without a price."""
    m = np.zeros((30, 3), dtype=bool)
    m[:22, 0] = True  # a: every positive, negatives 20 and 21
    m[:10, 1] = True
    m[20, 1] = True  # b: the first half and negative 20
    m[10:20, 2] = True  # c: the second half
    y = np.array([1] * 20 + [0] * 10, dtype=np.int8)
    cost = np.where(y == 1, 3.0, 1.0)
    priced = {f.restart: program(f.weights) for f in fit(m.astype(np.float32), y, cost, slots=3, seed=0, settings=replace(TrainSettings(), price=16.0))}
    assert priced == {0: [1, 2], 1: [1, 2], 2: [0], 3: [0]}
    plain = {f.restart: program(f.weights) for f in fit(m.astype(np.float32), y, cost, slots=3, seed=0, settings=replace(TrainSettings(), price=0.0))}
    assert all(p == [1, 2] for p in plain.values())
