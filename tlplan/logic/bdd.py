"""A small reduced ordered binary decision diagram (ROBDD) manager.

Guards of automaton transitions are Boolean functions over atomic
propositions.  Enumerating the ``2^|AP|`` letters is hopeless beyond a dozen
propositions, so guards are kept as BDDs: hash-consed nodes identified by
ints, canonical for the variable order, so two guards are equal functions
exactly when they are the same int.

Examples
--------
>>> bdd = BDD()
>>> a, b = bdd.var("a"), bdd.var("b")
>>> g = bdd.apply_or(bdd.apply_and(a, bdd.apply_not(b)), b)
>>> g == bdd.apply_or(a, b)
True
>>> bdd.to_str(g)
'a | b'
>>> bdd.evaluate(g, {"b"})
True
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

FALSE = 0
TRUE = 1

# The level of the two terminals: below every variable.
_TERMINAL_LEVEL = 1 << 30


class BDD:
    """A manager of hash-consed BDD nodes over named variables.

    Node ``0`` is false and node ``1`` is true.  Variables are ordered by the
    time they are declared (:meth:`declare` / :meth:`var`); declaring a new
    variable puts it below all existing ones, which keeps every existing node
    valid and canonical.
    """

    def __init__(self) -> None:
        self.true = TRUE
        self.false = FALSE
        self._level: list[int] = [_TERMINAL_LEVEL, _TERMINAL_LEVEL]
        self._low: list[int] = [FALSE, TRUE]
        self._high: list[int] = [FALSE, TRUE]
        self._unique: dict[tuple[int, int, int], int] = {}
        self._and_cache: dict[tuple[int, int], int] = {}
        self._or_cache: dict[tuple[int, int], int] = {}
        self._not_cache: dict[int, int] = {}
        self.names: list[str] = []
        self._index: dict[str, int] = {}

    # -- variables ---------------------------------------------------------

    def declare(self, *names: str) -> None:
        """Add the variables that are new, in the given order, below the others."""
        for name in names:
            if name not in self._index:
                self._index[name] = len(self.names)
                self.names.append(name)

    def has_var(self, name: str) -> bool:
        return name in self._index

    def var(self, name: str) -> int:
        """The function that is true exactly when ``name`` holds (declared if new)."""
        self.declare(name)
        return self._mk(self._index[name], FALSE, TRUE)

    def literal(self, name: str, positive: bool) -> int:
        """``name`` or ``!name``."""
        self.declare(name)
        level = self._index[name]
        return self._mk(level, FALSE, TRUE) if positive else self._mk(level, TRUE, FALSE)

    def cube(self, assignment: Mapping[str, bool]) -> int:
        """The conjunction of the literals of ``assignment``."""
        self.declare(*assignment)
        u = TRUE
        for name in sorted(assignment, key=self._index.__getitem__, reverse=True):
            level = self._index[name]
            u = self._mk(level, FALSE, u) if assignment[name] else self._mk(level, u, FALSE)
        return u

    def _mk(self, level: int, low: int, high: int) -> int:
        if low == high:
            return low
        key = (level, low, high)
        u = self._unique.get(key)
        if u is None:
            u = len(self._level)
            self._level.append(level)
            self._low.append(low)
            self._high.append(high)
            self._unique[key] = u
        return u

    # -- connectives -------------------------------------------------------

    def apply_and(self, u: int, v: int) -> int:
        return self._apply(u, v, FALSE, self._and_cache)

    def apply_or(self, u: int, v: int) -> int:
        return self._apply(u, v, TRUE, self._or_cache)

    def _apply(self, u: int, v: int, zero: int, cache: dict[tuple[int, int], int]) -> int:
        """``u & v`` (``zero`` false) or ``u | v`` (``zero`` true): the absorbing constant."""
        if u == zero or v == zero:
            return zero
        if u == 1 - zero or u == v:
            return v
        if v == 1 - zero:
            return u
        if u > v:
            u, v = v, u
        key = (u, v)
        r = cache.get(key)
        if r is None:
            lu, lv = self._level[u], self._level[v]
            level = min(lu, lv)
            u0, u1 = (self._low[u], self._high[u]) if lu == level else (u, u)
            v0, v1 = (self._low[v], self._high[v]) if lv == level else (v, v)
            r = self._mk(level, self._apply(u0, v0, zero, cache), self._apply(u1, v1, zero, cache))
            cache[key] = r
        return r

    def apply_not(self, u: int) -> int:
        if u <= TRUE:
            return 1 - u
        r = self._not_cache.get(u)
        if r is None:
            r = self._mk(self._level[u], self.apply_not(self._low[u]), self.apply_not(self._high[u]))
            self._not_cache[u] = r
            self._not_cache[r] = u
        return r

    def implies(self, u: int, v: int) -> int:
        return self.apply_or(self.apply_not(u), v)

    def conjoin(self, us: Iterable[int]) -> int:
        r = TRUE
        for u in us:
            r = self.apply_and(r, u)
        return r

    def disjoin(self, us: Iterable[int]) -> int:
        r = FALSE
        for u in us:
            r = self.apply_or(r, u)
        return r

    # -- queries -----------------------------------------------------------

    def restrict(self, u: int, assignment: Mapping[str, bool]) -> int:
        """``u`` with the variables of ``assignment`` fixed (unknown names are ignored).

        >>> bdd = BDD(); g = bdd.apply_and(bdd.var("a"), bdd.var("b"))
        >>> bdd.to_str(bdd.restrict(g, {"a": True}))
        'b'
        """
        fixed = {self._index[n]: bool(val) for n, val in assignment.items() if n in self._index}
        memo: dict[int, int] = {}

        def go(w: int) -> int:
            if w <= TRUE:
                return w
            r = memo.get(w)
            if r is None:
                level = self._level[w]
                if level in fixed:
                    r = go(self._high[w] if fixed[level] else self._low[w])
                else:
                    r = self._mk(level, go(self._low[w]), go(self._high[w]))
                memo[w] = r
            return r

        return go(u) if fixed else u

    def evaluate(self, u: int, letter: Iterable[str]) -> bool:
        """The value of ``u`` when exactly the propositions of ``letter`` hold."""
        held = letter if isinstance(letter, (set, frozenset)) else set(letter)
        while u > TRUE:
            u = self._high[u] if self.names[self._level[u]] in held else self._low[u]
        return u == TRUE

    def support(self, u: int) -> set[str]:
        """The names of the variables ``u`` depends on."""
        seen: set[int] = set()
        levels: set[int] = set()
        stack = [u]
        while stack:
            w = stack.pop()
            if w <= TRUE or w in seen:
                continue
            seen.add(w)
            levels.add(self._level[w])
            stack += (self._low[w], self._high[w])
        return {self.names[level] for level in levels}

    def cubes(self, u: int) -> list[dict[str, bool]]:
        """Disjoint cubes covering ``u``: one per path to true, high branch first.

        >>> bdd = BDD(); bdd.cubes(bdd.apply_or(bdd.var("a"), bdd.var("b")))
        [{'a': True}, {'a': False, 'b': True}]
        """
        out: list[dict[str, bool]] = []

        def walk(w: int, path: dict[str, bool]) -> None:
            if w == TRUE:
                out.append(dict(path))
            elif w != FALSE:
                name = self.names[self._level[w]]
                for value, child in ((True, self._high[w]), (False, self._low[w])):
                    path[name] = value
                    walk(child, path)
                    del path[name]

        walk(u, {})
        return out

    def to_str(self, u: int, rename: Mapping[str, str] | None = None) -> str:
        """A Spot-style guard: ``true``, ``false`` or a DNF such as ``a & !b | c``.

        The cubes are those of :meth:`cubes` after dropping literals that the
        rest of the cube makes redundant, so ``a | b`` prints as ``a | b``.
        ``rename`` maps variable names to the text printed for them.
        """
        if u <= TRUE:
            return "true" if u == TRUE else "false"
        terms = []
        for cube in self._prime_cover(u):
            names = sorted(cube, key=self._index.__getitem__)
            shown = [rename[n] if rename else n for n in names]
            terms.append(" & ".join(t if cube[n] else "!" + t for n, t in zip(names, shown)))
        return " | ".join(terms)

    def _prime_cover(self, u: int) -> list[dict[str, bool]]:
        """The cubes of ``u``, each shrunk while it stays inside ``u`` (fewer literals to read)."""
        cover = []
        for cube in self.cubes(u):
            for name in list(cube):
                value = cube.pop(name)
                if self.apply_and(self.cube(cube), self.apply_not(u)) != FALSE:
                    cube[name] = value
            if cube not in cover:
                cover.append(cube)
        return cover

    def node_count(self) -> int:
        """How many nodes the manager holds (terminals included)."""
        return len(self._level)
