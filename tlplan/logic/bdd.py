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

from tlplan.errors import TlplanError

FALSE = 0
TRUE = 1

# The level of the two terminals: below every variable.
_TERMINAL_LEVEL = 1 << 30

# The most cubes a printed guard may have (a 20-deep xor has 2^19).
MAX_CUBES = 100_000

# Guards printed by prefixing literals are stored every this many nodes.
_RUN = 64

# Up to this many variables the connectives recurse (one frame per variable,
# well inside Python's limit, and faster); beyond it they use an explicit stack.
RECURSIVE_VARIABLES = 256


class GuardTooLargeError(TlplanError):
    """A guard whose sum of products has more cubes than allowed."""


def _check_size(cubes: tuple, max_cubes: int) -> None:
    if len(cubes) > max_cubes:
        raise GuardTooLargeError(
            f"a guard has more than {max_cubes} cubes as a sum of products (a long chain of <-> or xor?); "
            "it cannot be printed"
        )


class BDD:
    """A manager of hash-consed BDD nodes over named variables.

    Node ``0`` is false and node ``1`` is true.  Variables are ordered by the
    time they are declared (:meth:`declare` / :meth:`var`); declaring a new
    variable puts it below all existing ones, which keeps every existing node
    valid and canonical.
    """

    def __init__(self) -> None:
        self._level: list[int] = [_TERMINAL_LEVEL, _TERMINAL_LEVEL]
        self._low: list[int] = [FALSE, TRUE]
        self._high: list[int] = [FALSE, TRUE]
        self._unique: dict[tuple[int, int, int], int] = {}
        self._and_cache: dict[tuple[int, int], int] = {}
        self._or_cache: dict[tuple[int, int], int] = {}
        self._not_cache: dict[int, int] = {}
        self._isop_cache: dict[tuple[int, int], tuple[int, tuple]] = {}
        self._cover_cache: dict[int, tuple[tuple[int, ...], ...]] = {}
        self.names: list[str] = []
        self._index: dict[str, int] = {}

    # -- variables ---------------------------------------------------------

    def declare(self, *names: str) -> None:
        """Add the variables that are new, in the given order, below the others."""
        for name in names:
            if name not in self._index:
                self._index[name] = len(self.names)
                self.names.append(name)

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
        """``u & v`` (``zero`` false) or ``u | v`` (``zero`` true): the absorbing constant.

        The recursion is one frame per variable; with more variables than
        :data:`RECURSIVE_VARIABLES` the same algorithm runs on an explicit stack.
        """
        if len(self.names) > RECURSIVE_VARIABLES:
            return self._apply_on_stack(u, v, zero, cache)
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

    def _apply_on_stack(self, u: int, v: int, zero: int, cache: dict[tuple[int, int], int]) -> int:
        """:meth:`_apply` without recursion: pairs to compute, then a marker
        that builds the node from its two results."""
        one = 1 - zero
        levels, lows, highs = self._level, self._low, self._high
        todo: list[tuple] = [(u, v)]
        results: list[int] = []
        while todo:
            item = todo.pop()
            if len(item) == 3:  # both cofactors are done
                key, level, _ = item
                high = results.pop()
                r = cache[key] = self._mk(level, results.pop(), high)
                results.append(r)
                continue
            u, v = item
            if u == zero or v == zero:
                results.append(zero)
            elif u == one or u == v:
                results.append(v)
            elif v == one:
                results.append(u)
            else:
                key = (u, v) if u < v else (v, u)
                known = cache.get(key)
                if known is not None:
                    results.append(known)
                    continue
                lu, lv = levels[u], levels[v]
                level = min(lu, lv)
                u0, u1 = (lows[u], highs[u]) if lu == level else (u, u)
                v0, v1 = (lows[v], highs[v]) if lv == level else (v, v)
                todo += ((key, level, None), (u1, v1), (u0, v0))
        return results[0]

    def apply_not(self, u: int) -> int:
        if u <= TRUE:
            return 1 - u
        r = self._not_cache.get(u)
        if r is None:
            for w in self._postorder(u, self._not_cache):
                r = self._mk(self._level[w], self._negated(self._low[w]), self._negated(self._high[w]))
                self._not_cache[w] = r
                self._not_cache[r] = w
        return self._not_cache[u]

    def _negated(self, w: int) -> int:
        return 1 - w if w <= TRUE else self._not_cache[w]

    def _postorder(self, u: int, done: Mapping[int, object]) -> list[int]:
        """The inner nodes below ``u`` (itself included) that are not in ``done``,
        children before parents, without recursion."""
        order: list[int] = []
        seen: set[int] = set()
        stack = [(u, False)]
        while stack:
            w, expanded = stack.pop()
            if expanded:
                order.append(w)
            elif w > TRUE and w not in seen and w not in done:
                seen.add(w)
                stack += ((w, True), (self._high[w], False), (self._low[w], False))
        return order

    def implies(self, u: int, v: int) -> int:
        return self.apply_or(self.apply_not(u), v)

    def conjoin(self, us: Iterable[int]) -> int:
        return fold_balanced(list(us), self.apply_and, TRUE)

    def disjoin(self, us: Iterable[int]) -> int:
        return fold_balanced(list(us), self.apply_or, FALSE)

    # -- queries -----------------------------------------------------------

    def restrict(self, u: int, assignment: Mapping[str, bool]) -> int:
        """``u`` with the variables of ``assignment`` fixed (unknown names are ignored).

        >>> bdd = BDD(); g = bdd.apply_and(bdd.var("a"), bdd.var("b"))
        >>> bdd.to_str(bdd.restrict(g, {"a": True}))
        'b'
        """
        fixed = {self._index[n]: bool(val) for n, val in assignment.items() if n in self._index}
        if not fixed:
            return u
        memo: dict[int, int] = {FALSE: FALSE, TRUE: TRUE}
        for w in self._postorder(u, memo):
            level, low, high = self._level[w], memo[self._low[w]], memo[self._high[w]]
            if level in fixed:
                memo[w] = high if fixed[level] else low
            else:
                memo[w] = self._mk(level, low, high)
        return memo[u]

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
        stack: list[tuple[int, dict[str, bool]]] = [(u, {})]
        while stack:
            w, path = stack.pop()
            if w == TRUE:
                out.append(path)
            elif w != FALSE:
                name = self.names[self._level[w]]
                stack += ((self._low[w], {**path, name: False}), (self._high[w], {**path, name: True}))
        return out

    def to_str(self, u: int, rename: Mapping[str, str] | None = None) -> str:
        """A Spot-style guard: ``true``, ``false`` or a DNF such as ``a & !b | c``.

        The cubes are an irredundant sum of products (:meth:`cover`): no cube
        and no literal can be dropped.  Shorter cubes come first, then cubes
        in variable order.  ``rename`` maps variable names to the text printed
        for them.  To print many guards, :meth:`printer` is faster.
        """
        return self.printer(rename)(u)

    def printer(self, rename: Mapping[str, str] | None = None, conjunction: str = " & "):
        """A function printing guards as :meth:`to_str` does, each node once.

        >>> bdd = BDD(); show = bdd.printer({"a": "0", "b": "1"}, conjunction="&")
        >>> show(bdd.apply_and(bdd.var("a"), bdd.apply_not(bdd.var("b"))))
        '0&!1'
        """
        texts: dict[int, str] = {FALSE: "false", TRUE: "true"}
        one_cube: set[int] = {TRUE}  # the nodes whose cover is a single cube
        literals: dict[int, str] = {}

        def literal(lit: int) -> str:
            text = literals.get(lit)
            if text is None:
                name = self.names[lit // 2]
                name = rename.get(name, name) if rename else name
                text = literals[lit] = "!" + name if lit % 2 else name
            return text

        def from_cover(w: int) -> str:
            cubes = self.cover(w)
            if len(cubes) == 1:
                one_cube.add(w)
            return " | ".join(conjunction.join(map(literal, cube)) for cube in cubes)

        def show(u: int) -> str:
            # Most guards are l & rest or l | rest with a literal l on top, and
            # share their rests: print each rest once and prefix it.  A run of
            # such nodes is joined in one go, stored every _RUN nodes, so a
            # 20,000-literal cube is not copied 20,000 times.
            chain: list[tuple[int, tuple[int, bool, int]]] = []  # (node, its _one_sided)
            w = u
            while w not in texts and (sided := self._one_sided(w)) is not None:
                chain.append((w, sided))
                w = sided[2]
            if w not in texts:
                texts[w] = from_cover(w)
            above: list[tuple[str, str]] = []
            base, cube = w, w in one_cube
            for i, (node, (lit, is_cube, _)) in enumerate(reversed(chain)):
                if is_cube and not cube:  # l & (several cubes): distribute
                    texts[node] = from_cover(node)
                    base, above, cube = node, [], node in one_cube
                    continue
                above.append((literal(lit), conjunction if is_cube else " | "))
                cube = cube and is_cube
                if len(above) == _RUN or i == len(chain) - 1:
                    tail = "" if base == TRUE else above[0][1] + texts[base]
                    texts[node] = "".join(t + sep for t, sep in reversed(above[1:])) + above[0][0] + tail
                    if cube:
                        one_cube.add(node)
                    base, above = node, []
            return texts[u]

        return show

    def cover(self, u: int, max_cubes: int = MAX_CUBES) -> tuple[tuple[int, ...], ...]:
        """An irredundant sum of products of ``u`` (Minato–Morreale, as Spot prints guards).

        Each cube is a tuple of literals ``2 * level + negated`` in variable
        order; cubes are sorted by length, then by their literals.  Computed
        once per node, so printing an automaton costs time linear in its size
        however many edges share a guard.

        Raises
        ------
        GuardTooLargeError
            When the cover would have more than ``max_cubes`` cubes (a parity
            of n propositions has 2^(n-1)): no sum of products of it is readable.
        """
        cubes = self._cover_cache.get(u)
        if cubes is None:
            cubes = self._cover_cache[u] = tuple(sorted(self._isop(u, u, max_cubes)[1], key=lambda c: (len(c), c)))
        return cubes

    def _isop(self, lower: int, upper: int, max_cubes: int) -> tuple[int, tuple[tuple[int, ...], ...]]:
        """``(f, cubes)``: an irredundant cover ``cubes`` of some ``f`` with
        ``lower <= f <= upper``, without recursion (one frame per variable
        would not do for thousands of propositions).

        Minato–Morreale: on the top variable ``x``, cover what only the
        ``!x`` side needs, what only the ``x`` side needs, then the rest
        without ``x``.
        """
        memo = self._isop_cache
        results: list[tuple[int, tuple]] = []
        todo: list[tuple] = [("solve", lower, upper)]
        while todo:
            step = todo.pop()
            if step[0] == "solve":
                _, lo, up = step
                if lo == FALSE:
                    results.append((FALSE, ()))
                elif up == TRUE:
                    results.append((TRUE, ((),)))
                elif (lo, up) in memo:
                    results.append(memo[lo, up])
                elif lo == up and (sided := self._one_sided(lo)) is not None:
                    todo += (("prefix", lo, sided), ("solve",) + (sided[2],) * 2)
                else:
                    level = min(self._level[lo], self._level[up])
                    lo0, lo1 = self._cofactors(lo, level)
                    up0, up1 = self._cofactors(up, level)
                    todo += (
                        ("sides", lo, up, level, lo0, lo1, up0, up1),
                        ("solve", self.apply_and(lo1, self.apply_not(up0)), up1),
                        ("solve", self.apply_and(lo0, self.apply_not(up1)), up0),
                    )
            elif step[0] == "sides":
                _, lo, up, level, lo0, lo1, up0, up1 = step
                side1 = results.pop()
                side0 = results.pop()
                rest = self.apply_or(
                    self.apply_and(lo0, self.apply_not(side0[0])), self.apply_and(lo1, self.apply_not(side1[0]))
                )
                todo += (("join", lo, up, level, side0, side1), ("solve", rest, self.apply_and(up0, up1)))
            elif step[0] == "prefix":
                _, lo, (literal, is_cube, _) = step
                below = results.pop()[1]
                cubes = tuple((literal, *c) for c in below) if is_cube else ((literal,), *below)
                _check_size(cubes, max_cubes)
                memo[lo, lo] = (lo, cubes)
                results.append(memo[lo, lo])
            else:
                _, lo, up, level, side0, side1 = step
                rest_cover = results.pop()
                x, not_x = self._mk(level, FALSE, TRUE), self._mk(level, TRUE, FALSE)
                f = self.apply_or(
                    self.apply_or(self.apply_and(not_x, side0[0]), self.apply_and(x, side1[0])), rest_cover[0]
                )
                cubes = (
                    tuple((2 * level + 1, *c) for c in side0[1])
                    + tuple((2 * level, *c) for c in side1[1])
                    + rest_cover[1]
                )
                _check_size(cubes, max_cubes)
                memo[lo, up] = (f, cubes)
                results.append((f, cubes))
        return results[0]

    def _one_sided(self, u: int) -> tuple[int, bool, int] | None:
        """For ``u = l & g`` or ``u = l | g`` with a literal ``l`` on top (most
        guards): ``(l, True for &, g)``; None for other nodes.  Their cover is
        ``l`` prefixed to each cube of ``g``, or the cube ``l`` then ``g``'s."""
        low, high, level = self._low[u], self._high[u], self._level[u]
        if FALSE in (low, high):
            return (2 * level, True, high) if low == FALSE else (2 * level + 1, True, low)
        if TRUE in (low, high):
            return (2 * level, False, low) if high == TRUE else (2 * level + 1, False, high)
        return None

    def _cofactors(self, u: int, level: int) -> tuple[int, int]:
        return (self._low[u], self._high[u]) if self._level[u] == level else (u, u)


def fold_balanced(items: list, combine, unit):
    """Combine ``items`` pairwise, round by round (``combine`` associative).

    A left fold over a long list in variable order rebuilds a growing chain
    at every step (quadratic); pairwise rounds do ``n log n`` work.

    >>> fold_balanced([1, 2, 3, 4, 5], lambda a, b: a + b, 0)
    15
    """
    if not items:
        return unit
    while len(items) > 1:
        items = [combine(items[i], items[i + 1]) if i + 1 < len(items) else items[i] for i in range(0, len(items), 2)]
    return items[0]
