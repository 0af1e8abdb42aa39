"""scLTL -> DFA, by formula progression with symbolic guards.

A state of the automaton is a *residual*: what the rest of the word must
satisfy.  Residuals are positive Boolean combinations of "closure elements"
(propositions, ``X g``, ``F g``, ``g U h``, ``g M h`` in canonical negation
normal form) kept as an antichain of conjunctions (a DNF with absorption),
which is a canonical form of a monotone function, so progression always
reaches finitely many residuals.

The successors of a residual are computed without enumerating letters: each
element progresses into a *partition* ``{successor residual: BDD guard}``
(the letters sending it to that residual; the letters sending it to false are
left out), and partitions combine under ``&`` / ``|`` by pairing cells and
intersecting guards.  Progression, finite traces with strong next::

    prog(a) = a in letter            prog(X f) = f
    prog(F f) = prog(f) | F f        prog(f U g) = prog(g) | prog(f) & (f U g)
    prog(f M g) = prog(f) & prog(g) | prog(g) & (f M g)

The residual ``true`` (nothing left to do) is accepting and absorbing; it is
not the residual of ``X true``, which still needs a letter.  The initial
residual is the formula as an obligation on a non-empty word, so the empty
word is never accepted.  The automaton is then
trimmed and minimised (:meth:`tlplan.logic.dfa.DFA.minimise`).

Examples
--------
>>> dfa = translate("F bread_s & F ice_cream_s")
>>> dfa.n_states, sorted(dfa.accepting)
(4, [1])
>>> dfa.accepts([{"bread_s"}, set(), {"ice_cream_s"}])
True
"""

from __future__ import annotations

import gc
from contextlib import contextmanager

from tlplan.errors import TlplanError
from tlplan.guard import DEFAULT_MAX_STATES, states_limit
from tlplan.logic.bdd import BDD, FALSE, TRUE, GuardTooLargeError, fold_balanced
from tlplan.logic.dfa import DFA
from tlplan.logic.formula import Atom, Binary, Const, Formula, Unary, check_cosafe, children, parse, postorder, to_text

# A residual: a set of conjunctions (frozensets of element ids); the empty set
# is false, the set holding the empty conjunction is true.
Residual = frozenset
RES_TRUE: Residual = frozenset({frozenset()})
RES_FALSE: Residual = frozenset()
# "Some letter follows": the residual of X true.  It differs from RES_TRUE
# (done, accepting), since strong next needs one more letter; the constant
# true, used as an element, means exactly that.
RES_MORE: Residual = frozenset({frozenset({0})})
Partition = dict  # Residual -> BDD guard, cells with the false residual left out

T_TRUE, T_FALSE = 0, 1  # term ids of the constants
# Conjunctions of residuals up to this long remember the partition of every
# suffix (residuals share tails); longer ones are combined pairwise.
_REMEMBERED_SUFFIX = 64
# State names longer than this are cut (a name is for reading; <-> nests double).
NAME_LIMIT = 500


def translate(formula: str | Formula, backend: str = "native", max_states: int | None = None) -> DFA:
    """Translate a syntactically co-safe formula into a minimal trimmed DFA.

    Parameters
    ----------
    formula : str or Formula
        Spot syntax (see :mod:`tlplan.logic.formula`) or a parsed formula.
    backend : {"native", "spot"}
        ``"spot"`` delegates to Spot's Python bindings when installed.
    max_states : int, optional
        Give up once the automaton (or the successors of one of its states)
        would have more states; default :data:`tlplan.guard.DEFAULT_MAX_STATES`.

    Raises
    ------
    FormulaSyntaxError, NotCoSafeError
        For a bad formula.
    TlplanError
        For an unknown backend, or ``"spot"`` without Spot.
    LimitError
        When the automaton outgrows ``max_states``.
    """
    text = formula if isinstance(formula, str) else to_text(formula)
    nnf = check_cosafe(parse(text), text)
    if backend == "native":
        with _cyclic_gc_paused():
            return _Progression(nnf, DEFAULT_MAX_STATES if max_states is None else max_states).dfa()
    if backend == "spot":
        # The negation normal form, where !X f is already X !f: Spot's LTLf
        # reading would take a negated X as a weak next.
        return _translate_with_spot(to_text(nnf))
    raise TlplanError(f"unknown translation backend {backend!r} (expected 'native' or 'spot')")


@contextmanager
def _cyclic_gc_paused():
    """Translation allocates millions of small acyclic objects (residuals,
    keys, edges); the cyclic collector, finding nothing, would double the time."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


def _translate_with_spot(text: str) -> DFA:
    """Spot's LTLf translation, handed over through HOA.

    ``from_ltlf`` encodes finite-trace semantics (strong X) with an ``alive``
    proposition; a deterministic Büchi automaton of that is made a finite
    automaton by ``to_finite``, whose Büchi marks mean "the word may end here".
    Reading it back (:func:`tlplan.logic.hoa.dfa_from_hoa`) makes accepting
    states absorbing, which gives the good-prefix language, then minimises.
    """
    try:
        import spot
    except ImportError as exc:
        raise TlplanError(
            "the 'spot' backend needs Spot's Python bindings (import spot failed); "
            "install Spot (https://spot.lre.epita.fr/) or use the 'native' backend"
        ) from exc
    from tlplan.logic.hoa import dfa_from_hoa

    ltl = spot.from_ltlf(spot.formula(text))
    automaton = spot.to_finite(spot.translate(ltl, "buchi", "deterministic", "sbacc"))
    return dfa_from_hoa(automaton.to_str("hoa"))


class _Progression:
    """Interned NNF terms, their partitions, and the exploration of residuals."""

    def __init__(self, nnf: Formula, max_states: int):
        self.max_states = max_states
        self.bdd = BDD()
        self.ap: list[str] = []
        self._declared: set[str] = set()
        self.keys: list[tuple] = [("const", True), ("const", False)]
        self.ids: dict[tuple, int] = {k: i for i, k in enumerate(self.keys)}
        self.root = self.term(nnf)
        self._term_partitions: dict[int, Partition] = {}
        self._conj_partitions: dict[tuple, Partition] = {}
        self._residual_of: dict[int, Residual] = {}
        self._simplified: dict[Residual, Residual] = {}
        self._implies: dict[tuple[int, int], bool] = {}
        self._texts: dict[int, str] = {}

    # -- interning ---------------------------------------------------------

    def term(self, f: Formula) -> int:
        """The id of the canonical term of an NNF formula (a DAG: each node once)."""
        terms: dict[int, int] = {}
        for g in postorder(f):
            terms[id(g)] = self._term_of(g, [terms[id(c)] for c in children(g)])
        return terms[id(f)]

    def _term_of(self, g: Formula, parts: list[int]) -> int:
        if isinstance(g, Const):
            return T_TRUE if g.value else T_FALSE
        if isinstance(g, Atom):
            return self.boolean(self.literal(g.name, True))
        if isinstance(g, Unary):
            if g.op == "!":
                assert isinstance(g.arg, Atom)  # in negation normal form only atoms are negated
                return self.boolean(self.literal(g.arg.name, False))
            return self.unary(g.op, parts[0])
        assert isinstance(g, Binary)  # the last of the four node kinds
        if g.op in ("&", "|"):
            return self.junction(g.op, tuple(parts))
        return self.until(*parts) if g.op == "U" else self.strong_release(*parts)

    def intern(self, key: tuple) -> int:
        i = self.ids.get(key)
        if i is None:
            i = self.ids[key] = len(self.keys)
            self.keys.append(key)
        return i

    def literal(self, name: str, positive: bool) -> int:
        """The BDD of a literal; the first appearance of ``name`` declares its variable."""
        if name not in self._declared:
            self._declared.add(name)
            self.ap.append(name)  # BDD order = order of first appearance, as in Spot
        return self.bdd.literal(name, positive)

    def boolean(self, node: int) -> int:
        """The term of a Boolean function (one element, however many propositions)."""
        return T_TRUE if node == TRUE else T_FALSE if node == FALSE else self.intern(("bool", node))

    def unary(self, op: str, arg: int) -> int:
        if arg == T_FALSE or op == "F" and arg == T_TRUE:
            return arg  # X false = F false = false; F true = true (traces are non-empty)
        return self.intern((op, arg))

    def until(self, left: int, right: int) -> int:
        if right in (T_TRUE, T_FALSE) or left == T_FALSE:
            return right
        return self.unary("F", right) if left == T_TRUE else self.intern(("U", left, right))

    def strong_release(self, left: int, right: int) -> int:
        # f M g = g U (f & g)
        if right == T_FALSE or left == T_FALSE:
            return T_FALSE
        if left == T_TRUE:
            return right
        return self.unary("F", left) if right == T_TRUE else self.intern(("M", left, right))

    def junction(self, op: str, parts: tuple[int, ...]) -> int:
        """Flattened, sorted, deduplicated ``&`` / ``|``; constants absorbed.

        The Boolean parts become one Boolean term (so ``p & !p`` is false and
        a 20,000-proposition conjunction is one guard), the ``X`` parts one
        ``X`` (``X f & X g = X (f & g)``, strong next), and in a disjunction
        the ``F`` parts one ``F`` (``F f | F g = F (f | g)``).
        """
        unit, zero = (T_TRUE, T_FALSE) if op == "&" else (T_FALSE, T_TRUE)
        flat: set[int] = set()
        for p in parts:
            key = self.keys[p]
            flat.update(key[1] if key[0] == op else (p,))
        flat.discard(unit)
        if zero in flat:
            return zero
        merge = ("bool", "X") if op == "&" else ("bool", "X", "F")
        by_kind: dict[str, list[int]] = {}
        for p in flat:
            if self.keys[p][0] in merge:
                by_kind.setdefault(self.keys[p][0], []).append(p)
        for kind, same in by_kind.items():
            if len(same) > 1:
                flat.difference_update(same)
                flat.add(self._merged(op, kind, sorted(same)))
        flat.discard(unit)
        if zero in flat:
            return zero
        if len(flat) <= 1:
            return flat.pop() if flat else unit
        return self.intern((op, tuple(sorted(flat))))

    def _merged(self, op: str, kind: str, same: list[int]) -> int:
        if kind == "bool":
            nodes = [self.keys[p][1] for p in same]
            return self.boolean(self.bdd.conjoin(nodes) if op == "&" else self.bdd.disjoin(nodes))
        return self.unary(kind, self.junction(op, tuple(self.keys[p][1] for p in same)))

    def _bottom_up(self, t: int, memo: dict, deps, compute):
        """``memo[t]`` for term ``t``, computing first (without recursion) the
        terms ``deps`` says it needs."""
        known = memo.get(t)
        if known is not None:
            return known
        stack = [(t, False)]
        while stack:
            u, ready = stack.pop()
            if u in memo:
                continue
            if ready:
                memo[u] = compute(u)
            else:
                stack.append((u, True))
                stack += ((d, False) for d in deps(u) if d not in memo)
        return memo[t]

    # -- residuals ---------------------------------------------------------

    def residual(self, t: int) -> Residual:
        """The residual (DNF over elements) of term ``t``."""
        return self._bottom_up(t, self._residual_of, self._junction_parts, self._residual_from_parts)

    def _junction_parts(self, t: int) -> tuple[int, ...]:
        key = self.keys[t]
        return key[1] if key[0] in ("&", "|") else ()

    def _residual_from_parts(self, t: int) -> Residual:
        key = self.keys[t]
        if key[0] == "const":
            return RES_TRUE if key[1] else RES_FALSE
        if key[0] in ("&", "|"):
            parts = [self._residual_of[part] for part in key[1]]
            return (
                fold_balanced(parts, _res_and, RES_TRUE) if key[0] == "&" else fold_balanced(parts, _res_or, RES_FALSE)
            )
        return frozenset({frozenset({t})})

    def obligation(self, t: int) -> Residual:
        """The residual of "term ``t`` holds from the next letter on" (a letter must come)."""
        r = self.residual(t)
        return RES_MORE if r == RES_TRUE else r

    def simplified(self, residual: Residual) -> Residual:
        """``residual`` without the conjuncts and disjuncts that others make redundant.

        Progression piles up disjuncts such as ``F b | F (a & F b)``; the
        second implies the first, so it goes (and in a conjunction the
        implied conjunct goes).  Removal is greedy in a fixed order and only
        ever against a part still present, so something always remains.
        """
        r = self._simplified.get(residual)
        if r is None:
            conjs = [self._drop_implied(sorted(c), self.term_implies) for c in sorted(residual, key=sorted)]
            kept = self._drop_implied(conjs, lambda weak, strong: self._conj_implies(strong, weak))
            r = self._simplified[residual] = frozenset(frozenset(c) for c in kept)
        return r

    @staticmethod
    def _drop_implied(parts: list, implies) -> list:
        """Remove each part that ``implies(other, part)`` for another remaining part."""
        kept = list(parts)
        for part in parts:
            if any(o is not part and implies(o, part) for o in kept):
                kept.remove(part)
        return kept

    def _conj_implies(self, c1: list[int], c2: list[int]) -> bool:
        return all(any(self.term_implies(e1, e2) for e1 in c1) for e2 in c2)

    def term_implies(self, t1: int, t2: int) -> bool:
        """A sound (incomplete) syntactic test of ``t1 -> t2``."""
        if t1 == t2 or t1 == T_FALSE or t2 == T_TRUE:
            return True
        key = (t1, t2)
        r = self._implies.get(key)
        if r is None:
            r = self._implies[key] = self._decide_implies(t1, t2)
        return r

    def _decide_implies(self, t1: int, t2: int) -> bool:
        k1, k2 = self.keys[t1], self.keys[t2]
        if k2[0] == "&":
            return all(self.term_implies(t1, c) for c in k2[1])
        if k1[0] == "|":
            return all(self.term_implies(c, t2) for c in k1[1])
        if k1[0] == "&" and any(self.term_implies(c, t2) for c in k1[1]):
            return True
        if k2[0] == "|" and any(self.term_implies(t1, c) for c in k2[1]):
            return True
        if k1[0] == k2[0] == "bool":
            return self.bdd.apply_and(k1[1], self.bdd.apply_not(k2[1])) == FALSE
        if k2[0] == "F":
            if k1[0] == "bool":
                return self.term_implies(t1, k2[1])
            return any(self.term_implies(g, k2[1]) or self.term_implies(g, t2) for g in self._eventually(t1))
        if k2[0] == "U":
            # g implies f U g; and f U g implies f' U g' when f implies f' and g implies g'
            if self.term_implies(t1, k2[2]):
                return True
            return k1[0] == "U" and self.term_implies(k1[1], k2[1]) and self.term_implies(k1[2], k2[2])
        return k1[0] == k2[0] == "X" and self.term_implies(k1[1], k2[1])

    def _eventually(self, t: int) -> tuple[int, ...]:
        """Terms that hold at some position when element ``t`` holds now."""
        key = self.keys[t]
        return {"X": key[1:2], "F": key[1:2], "U": key[2:3], "M": key[1:3]}.get(key[0], ())

    # -- partitions --------------------------------------------------------

    def partition(self, t: int) -> Partition:
        """The letters sending term ``t`` to each successor residual."""
        return self._bottom_up(t, self._term_partitions, self._partition_needs, self._partition_of)

    def _partition_needs(self, t: int) -> tuple[int, ...]:
        key = self.keys[t]
        if key[0] in ("&", "|"):
            return key[1]
        return {"F": key[1:2], "U": key[1:3], "M": key[1:3]}.get(key[0], ())

    def _partition_of(self, t: int) -> Partition:
        key = self.keys[t]
        kind = key[0]
        if kind == "const":
            return {RES_TRUE: TRUE} if key[1] else {}
        if kind == "bool":
            return {RES_TRUE: key[1]}
        if kind == "X":
            return {self.obligation(key[1]): TRUE}
        if kind in ("&", "|"):
            parts = [self.partition(c) for c in key[1]]
            if kind == "&":
                return fold_balanced(parts, self.and_partitions, {RES_TRUE: TRUE})
            return fold_balanced(parts, self.or_partitions, {})
        stay = {self.residual(t): TRUE}
        if kind == "F":
            return self.or_partitions(self.partition(key[1]), stay)
        left, right = self.partition(key[1]), self.partition(key[2])
        if kind == "U":
            return self.or_partitions(right, self.and_partitions(left, stay))
        return self.or_partitions(self.and_partitions(left, right), self.and_partitions(right, stay))

    def and_partitions(self, p: Partition, q: Partition) -> Partition:
        return self._pair(p, q, _res_and)

    def or_partitions(self, p: Partition, q: Partition) -> Partition:
        if not p or not q:
            return p or q
        # A letter sends the disjunction to false only if it sends both sides
        # there, so the false cells take part in the pairing.
        return self._pair(self._with_false_cell(p), self._with_false_cell(q), _res_or)

    def _with_false_cell(self, p: Partition) -> Partition:
        rest = self.bdd.apply_not(self.bdd.disjoin(p.values()))
        return {**p, RES_FALSE: rest} if rest != FALSE else p

    def _pair(self, p: Partition, q: Partition, combine) -> Partition:
        out: Partition = {}
        and_, or_, simplified = self.bdd.apply_and, self.bdd.apply_or, self.simplified
        for r1, g1 in p.items():
            for r2, g2 in q.items():
                g = and_(g1, g2)
                if g != FALSE:
                    # simplified at once: unsimplified cells (F b | F (a & F b), nested
                    # untils) would multiply through the pairings
                    r = simplified(combine(r1, r2))
                    if r:
                        out[r] = or_(out[r], g) if r in out else g
            if len(out) > self.max_states:  # each cell is a successor state
                raise states_limit("DFA", self.max_states)
        return out

    def successors(self, residual: Residual) -> Partition:
        out: Partition = {}
        for conj in sorted(residual, key=sorted):
            out = self.or_partitions(out, self.conjunction(tuple(sorted(conj))))
        return out

    def conjunction(self, elements: tuple[int, ...]) -> Partition:
        """The partition of a conjunction of elements, built from the right:
        residuals share tails, so every suffix is remembered (up to a length;
        longer conjunctions are combined pairwise)."""
        memo = self._conj_partitions
        p = memo.get(elements)
        if p is not None:
            return p
        if len(elements) > _REMEMBERED_SUFFIX:
            p = memo[elements] = fold_balanced(
                [self.partition(e) for e in elements], self.and_partitions, {RES_TRUE: TRUE}
            )
            return p
        start = len(elements)
        while start > 0 and elements[start - 1 :] in memo:
            start -= 1
        p = memo[elements[start:]] if start < len(elements) else {RES_TRUE: TRUE}
        for i in range(start - 1, -1, -1):
            p = memo[elements[i:]] = self.and_partitions(self.partition(elements[i]), p)
        return p

    # -- exploration -------------------------------------------------------

    def dfa(self) -> DFA:
        initial = self.simplified(self.obligation(self.root))
        number = {initial: 0}
        order = [initial]
        transitions = []
        for residual in order:  # grows while iterating: breadth-first
            src = number[residual]
            for succ, guard in self.successors(residual).items():
                succ = self.simplified(succ)
                if succ not in number:
                    number[succ] = len(order)
                    order.append(succ)
                    if len(order) > self.max_states:
                        raise states_limit("DFA", self.max_states)
                transitions.append((src, guard, number[succ]))
        accepting = frozenset({number[RES_TRUE]} if RES_TRUE in number else ())
        names = [self.residual_text(r) for r in order]
        dfa = DFA(tuple(self.ap), self.bdd, len(order), 0, accepting, transitions, names)
        return dfa.minimise()

    def residual_text(self, residual: Residual) -> str:
        """The residual in Spot syntax; ``accepted`` for the accepting one.
        Names are for reading: one longer than :data:`NAME_LIMIT` is cut with ``…``."""
        if residual == RES_TRUE:
            return "accepted"
        terms = []
        for conj in sorted(residual, key=sorted):
            nested = len(conj) > 1 or len(residual) > 1
            terms.append(" & ".join(self.term_text(e, nested) for e in sorted(conj)) or "true")
        return _cut(" | ".join(terms))

    def term_text(self, t: int, nested: bool = False) -> str:
        """Spot syntax for term ``t`` (parenthesised if ``nested`` and binary)."""
        text = self._bottom_up(t, self._texts, self._text_needs, self._text_of)
        binary = self.keys[t][0] in ("&", "|", "U", "M") or self.keys[t][0] == "bool" and " " in text
        return f"({text})" if nested and binary else text

    def _text_needs(self, t: int) -> tuple[int, ...]:
        key = self.keys[t]
        if key[0] in ("&", "|"):
            return key[1]
        return key[1:] if key[0] in ("X", "F", "U", "M") else ()

    def _text_of(self, t: int) -> str:
        key = self.keys[t]
        kind = key[0]
        if kind == "const":
            return "true" if key[1] else "false"
        if kind == "bool":
            try:
                return _cut(
                    " | ".join(" & ".join(self._literal_text(lit) for lit in c) for c in self.bdd.cover(key[1], 64))
                )
            except GuardTooLargeError:
                return f"<a Boolean function of {len(self.bdd.support(key[1]))} propositions>"
        if kind in ("X", "F"):
            return _cut(f"{kind} {self.term_text(key[1], nested=True)}")
        if kind in ("&", "|"):
            return _cut(f" {kind} ".join(self.term_text(c, nested=True) for c in key[1]))
        return _cut(f"{self.term_text(key[1], True)} {kind} {self.term_text(key[2], True)}")

    def _literal_text(self, literal: int) -> str:
        name = self.bdd.names[literal // 2]
        return "!" + name if literal % 2 else name


def _cut(text: str) -> str:
    return text if len(text) <= NAME_LIMIT else text[: NAME_LIMIT - 1] + "…"


def _res_and(r1: Residual, r2: Residual) -> Residual:
    if r1 == RES_TRUE or not r2:
        return r2
    if r2 == RES_TRUE or not r1:
        return r1
    if len(r1) == 1 and len(r2) == 1:  # the common case: nothing to absorb
        return frozenset({next(iter(r1)) | next(iter(r2))})
    return _absorb({a | b for a in r1 for b in r2})


def _res_or(r1: Residual, r2: Residual) -> Residual:
    if not r1 or r2 == RES_TRUE:
        return r2
    if not r2 or r1 == RES_TRUE:
        return r1
    return _absorb(r1 | r2)


def _absorb(conjs) -> Residual:
    """Drop each conjunction that contains another one (``a | a & b == a``)."""
    unique = set(conjs)
    singles = {next(iter(c)) for c in unique if len(c) == 1}
    # Most residuals are disjunctions of single elements: test those by membership.
    wide = sorted((c for c in unique if len(c) > 1 and singles.isdisjoint(c)), key=len)
    kept = [c for c in unique if len(c) <= 1]
    if frozenset() in unique:
        return RES_TRUE
    for i, c in enumerate(wide):
        if not any(k < c for k in wide[:i]):
            kept.append(c)
    return frozenset(kept)
