"""Multi-shot solving: a program grounded once over ``#external`` inputs, then solved for many inputs.

The counterpart of :func:`hilp.logic.asp.solve` for questions that repeat with different facts (the
simulator's queries, the planner's growing horizon). :class:`Grounded` hands clingo a program and
the input atoms it may be asked about, declared ``#external``; clingo grounds it once. Each
:meth:`Grounded.solve` then sets the inputs that are true (every other one is false) by
``assign_external`` — only those that changed since the last call — and solves. For a stratified
program, the one answer set under those inputs is the one a fresh ``clingo.Control`` grounding the
same rules over the true inputs as facts would find: externals that are false derive nothing.

The ground program is read back as clingo writes it (an observer), so :meth:`Grounded.live` can
say which ground rules can fire under a set of true inputs: those whose positive input literals are
all true and whose negated ones all false. Every other rule has a false body whatever else holds,
so two input sets with the same live rules have the same answer sets — a cache key far smaller
than the facts themselves (a precondition reads one corridor of the map, not the whole map).

Symbols are copied out of the model inside the callback, and turned into hilp values once per
symbol (a cache): a model's atoms repeat from call to call.
"""

from __future__ import annotations

from typing import Callable, Hashable, Mapping, Optional

import clingo

from . import asp
from .errors import InputError
from .terms import Atom


class Grounded:
    """A program and its external inputs, grounded once; solved as often as asked.

    ``inputs`` maps a tag (the part a fact is input to, e.g. ``"pre"``) to a mapping from each
    input's key (the caller's: hilp passes an atom's text) to the external atom standing for it
    (``pre(0,a)``); questions name inputs by key. The program must declare
    every one ``#external``, and each ground rule reads inputs of one tag only. The model's shown
    symbols come back as ``(tag, atom)`` pairs: a shown ``tag(W,a)`` gives ``(tag, a)``, the last
    argument read as an atom (zero-arity names too). ``rank`` orders inputs that anchor equally
    many ground rules (lower first): inputs that are true in few questions make better anchors.
    """

    def __init__(self, program: str, inputs: Mapping[str, Mapping[Hashable, Atom]], *, origin: str = "<program>", scripts: bool = False, rank: Optional[Callable[[Hashable], int]] = None):
        if scripts:
            asp._enable_python()
        logger = asp._Logger()
        self._ctl = clingo.Control(["--warn=none"], logger=logger, message_limit=5)
        observer = _Rules()
        self._ctl.register_observer(observer)
        try:
            self._ctl.add("base", [], program)
            self._ctl.ground([("base", [])])
        except RuntimeError as err:
            detail = "; ".join(logger.errors) or str(err).split("error:", 1)[-1].strip() or "clingo could not ground the program"
            raise InputError(origin, detail) from None
        atoms = self._ctl.symbolic_atoms
        self._literal: dict = {}
        self.universe: dict = {}
        for tag, externals in inputs.items():
            keys = list(externals)
            # one call into clingo's term parser for all of a tag's externals, not one per atom
            symbols = clingo.parse_term("(" + ",".join(str(externals[k]) for k in keys) + ",)").arguments if keys else []
            lits = {}
            for k, sym in zip(keys, symbols):
                found = atoms[sym]
                assert found is not None and found.is_external, f"not declared #external: {sym}"
                lits[k] = found.literal
            self._literal[tag] = lits
            self.universe[tag] = frozenset(keys)
        self._true: dict = {tag: frozenset() for tag in inputs}
        self._read: dict = {}
        self.solves = 0
        self._index_rules(observer, rank or (lambda key: 0))

    def _index_rules(self, observer: "_Rules", rank: Callable[[Hashable], int]) -> None:
        """Each ground rule with input literals, filed under its tag and its rarest positive input."""
        key_of = {lit: (tag, a) for tag, lits in self._literal.items() for a, lit in lits.items()}
        rules = []
        for body in observer.bodies:
            pos = [key_of[b] for b in body if b > 0 and b in key_of]
            neg = [key_of[-b] for b in body if b < 0 and -b in key_of]
            if pos or neg:
                tags = {t for t, _ in pos + neg}
                assert len(tags) == 1, "a ground rule reads the inputs of one part"
                rules.append((tags.pop(), frozenset(a for _, a in pos), frozenset(a for _, a in neg)))
        uses: dict = {}
        for tag, pos, _ in rules:
            for a in pos:
                uses[tag, a] = uses.get((tag, a), 0) + 1
        self._by_input: dict = {tag: {} for tag in self._literal}
        self._unanchored: dict = {tag: [] for tag in self._literal}  # negated inputs only: always checked
        for i, (tag, pos, neg) in enumerate(rules):
            if pos:
                anchor = min(pos, key=lambda a: (uses[tag, a], rank(a), str(a)))  # str: not set order
                self._by_input[tag].setdefault(anchor, []).append((i, pos, neg))
            else:
                self._unanchored[tag].append((i, pos, neg))
        self._anchors = {tag: frozenset(index) for tag, index in self._by_input.items()}
        self.exact_live = not observer.other  # only normal rules were written: live() is a sound key

    def live(self, tag: str, true: frozenset) -> frozenset:
        """The ground rules (by number) reading ``tag`` inputs that can fire when exactly ``true`` are true.

        Two input sets with the same live rules have the same answer sets (see the module's notes).
        """
        out = []
        by_input = self._by_input[tag]
        for a in true & self._anchors[tag]:
            for i, pos, neg in by_input[a]:
                if true.issuperset(pos) and true.isdisjoint(neg):
                    out.append(i)
        for i, _, neg in self._unanchored[tag]:
            if true.isdisjoint(neg):
                out.append(i)
        return frozenset(out)

    def solve(self, true: Mapping[str, frozenset]) -> Optional[list]:
        """The shown ``(tag, atom)`` pairs of the first model with exactly ``true[tag]`` inputs true
        (every tag not given keeps the inputs of the last call); None if there is none."""
        assign = self._ctl.assign_external
        for tag, atoms in true.items():
            lit = self._literal[tag]
            old = self._true[tag]
            for a in old - atoms:
                assign(lit[a], False)
            for a in atoms - old:
                assign(lit[a], True)
            self._true[tag] = atoms
        self.solves += 1
        return self._first_model()

    def _first_model(self) -> Optional[list]:
        found: list = []
        read = self._read

        def on_model(model: clingo.Model) -> bool:
            for sym in model.symbols(shown=True):
                pair = read.get(sym)
                if pair is None:
                    pair = read[sym] = (sym.name, asp.symbol_to_atom(sym.arguments[-1]))
                found.append(pair)
            found.append(None)  # a model was found (it may show nothing)
            return False

        self._ctl.solve(on_model=on_model)
        if not found:
            return None
        found.pop()
        return found


class _Rules(clingo.Observer):
    """The bodies of the ground normal rules clingo writes; ``other`` if it writes anything else."""

    def __init__(self) -> None:
        self.bodies: list = []
        self.other = False

    def rule(self, choice: bool, head, body) -> None:
        if choice:
            self.other = True
        self.bodies.append(tuple(body))

    def weight_rule(self, choice: bool, head, lower_bound: int, body) -> None:
        self.other = True


class Steps:
    """A program grounded part by part (a planning horizon growing one step at a time).

    :meth:`add` hands clingo a parametrised part's text, :meth:`ground` grounds one instance of a
    part (``("step", [3])``) on top of what is grounded already, and :meth:`satisfiable` solves
    with the given externals true (every other one false, as clingo leaves them).
    """

    def __init__(self, *, origin: str = "<program>", scripts: bool = False):
        if scripts:
            asp._enable_python()
        self._logger = asp._Logger()
        self._ctl = clingo.Control(["--warn=none"], logger=self._logger, message_limit=5)
        self._origin = origin

    def add(self, part: str, params: list, text: str) -> None:
        self._ctl.add(part, params, text)

    def ground(self, part: str, args: list) -> None:
        try:
            self._ctl.ground([(part, [clingo.Number(a) if isinstance(a, int) else clingo.Function(a) for a in args])])
        except RuntimeError as err:
            detail = "; ".join(self._logger.errors) or str(err).split("error:", 1)[-1].strip() or "clingo could not ground the program"
            raise InputError(self._origin, detail) from None

    def set_external(self, text: str, value: bool) -> None:
        self._ctl.assign_external(clingo.parse_term(text), value)

    def satisfiable(self) -> bool:
        return bool(self._ctl.solve().satisfiable)
