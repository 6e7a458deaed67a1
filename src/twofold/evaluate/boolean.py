"""Boolean strokes (Rivers §4.4): expressions over strokes, evaluated on the posed geometry of a view.

Syntax::

    expr   := term   (("+" | "|" | "∪" | "-" | "−") term)*      union and difference, left to right
    term   := factor (("*" | "&" | "∩") factor)*                intersection binds tighter
    factor := NAME | '"' any text '"' | "(" expr ")"

A NAME is a run of characters other than white space, the operators and parentheses; a stroke id or
name with such characters (``ear-left``) is written in double quotes. A name refers to a stroke id,
or else to the one stroke with that name. In stroke A's expression, A means A's own drawn shape; any
other stroke B means what B draws (B's own expression, if it has one), so expressions may build on
each other but not in a cycle. Outlines are filled polygons (open strokes are closed for this);
the geometry is computed with shapely.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from twofold.errors import TwofoldError

UNION = frozenset("+|∪")
INTERSECTION = frozenset("*&∩")
DIFFERENCE = frozenset("-−")
_SPECIAL = UNION | INTERSECTION | DIFFERENCE | frozenset('()"')


class BooleanSyntaxError(TwofoldError):
    """An expression that does not parse; ``column`` is 1-based."""

    def __init__(self, text: str, column: int, message: str) -> None:
        self.text, self.column, self.detail = text, column, message
        super().__init__(f"column {column}: {message} in {text!r}")


@dataclass(frozen=True)
class Name:
    name: str
    column: int


@dataclass(frozen=True)
class Op:
    op: str  # "union", "intersection" or "difference"
    left: Expr
    right: Expr


Expr = Name | Op


def _tokens(text: str) -> list[tuple[str, str, int]]:
    """(kind, value, column) with kind one of 'name', 'op', '(', ')'."""
    out: list[tuple[str, str, int]] = []
    i = 0
    while i < len(text):
        ch = text[i]
        if ch.isspace():
            i += 1
        elif ch in "()":
            out.append((ch, ch, i + 1))
            i += 1
        elif ch in UNION or ch in INTERSECTION or ch in DIFFERENCE:
            kind = "union" if ch in UNION else "intersection" if ch in INTERSECTION else "difference"
            out.append(("op", kind, i + 1))
            i += 1
        elif ch == '"':
            end = text.find('"', i + 1)
            if end < 0:
                raise BooleanSyntaxError(text, i + 1, "a quote that is never closed")
            if end == i + 1:
                raise BooleanSyntaxError(text, i + 1, "an empty quoted name")
            out.append(("name", text[i + 1:end], i + 1))
            i = end + 1
        else:
            j = i
            while j < len(text) and not text[j].isspace() and text[j] not in _SPECIAL:
                j += 1
            out.append(("name", text[i:j], i + 1))
            i = j
    return out


def parse_expression(text: str) -> Expr:
    """The syntax tree of a Boolean expression, or `BooleanSyntaxError` with the column."""
    toks = _tokens(text)
    pos = 0

    def peek() -> tuple[str, str, int] | None:
        return toks[pos] if pos < len(toks) else None

    def factor() -> Expr:
        nonlocal pos
        tok = peek()
        if tok is None:
            raise BooleanSyntaxError(text, len(text) + 1, "a stroke name expected at the end")
        kind, value, col = tok
        if kind == "name":
            pos += 1
            return Name(value, col)
        if kind == "(":
            pos += 1
            inner = expr()
            close = peek()
            if close is None or close[0] != ")":
                where = close[2] if close else len(text) + 1
                raise BooleanSyntaxError(text, where, f"')' expected to close the '(' at column {col}")
            pos += 1
            return inner
        raise BooleanSyntaxError(text, col, f"a stroke name expected, found {value if kind != 'op' else text[col - 1]!r}")

    def term() -> Expr:
        nonlocal pos
        left = factor()
        while (tok := peek()) is not None and tok[0] == "op" and tok[1] == "intersection":
            pos += 1
            left = Op("intersection", left, factor())
        return left

    def expr() -> Expr:
        nonlocal pos
        left = term()
        while (tok := peek()) is not None and tok[0] == "op" and tok[1] in ("union", "difference"):
            pos += 1
            left = Op(tok[1], left, term())
        return left

    if not toks:
        raise BooleanSyntaxError(text, 1, "an empty expression")
    tree = expr()
    if pos < len(toks):
        kind, value, col = toks[pos]
        raise BooleanSyntaxError(text, col, f"unexpected {value!r}")
    return tree


def names(tree: Expr) -> list[Name]:
    """Every name in the expression, left to right."""
    if isinstance(tree, Name):
        return [tree]
    return names(tree.left) + names(tree.right)


def resolve_name(name: str, ids: Mapping[str, int], by_name: Mapping[str, list[int]]) -> int | str:
    """The stroke index a name refers to, or a message saying why it refers to none."""
    if name in ids:
        return ids[name]
    hits = by_name.get(name, [])
    if len(hits) == 1:
        return hits[0]
    if len(hits) > 1:
        return f"the name {name!r} belongs to {len(hits)} strokes; use a stroke id"
    return f"no stroke has the id or name {name!r}"


def _union_terms(tree: Expr) -> list[Expr]:
    """The operands of a chain of unions (a + b + c), so that they are merged in one call."""
    if isinstance(tree, Op) and tree.op == "union":
        return _union_terms(tree.left) + _union_terms(tree.right)
    return [tree]


def evaluate(tree: Expr, operand: Callable[[str], object]):  # noqa: ANN201
    """The shapely geometry of ``tree``; ``operand(name)`` gives each name's geometry."""
    import shapely

    if isinstance(tree, Name):
        return operand(tree.name)
    if tree.op == "union":
        return shapely.union_all([evaluate(t, operand) for t in _union_terms(tree)])
    left, right = evaluate(tree.left, operand), evaluate(tree.right, operand)
    if tree.op == "intersection":
        return left.intersection(right)
    return left.difference(right)


#: rings of a Boolean result smaller than this (square pixels) are round-off slivers, not drawn
MIN_RING_AREA_PX2 = 0.5


def rings_of(geometry) -> list[NDArray[np.float64]]:  # noqa: ANN001
    """The closed rings of a shapely geometry's polygons (exteriors and holes), last point dropped.

    Slivers below `MIN_RING_AREA_PX2` that overlay operations leave behind are dropped.
    """
    import shapely

    rings: list[NDArray[np.float64]] = []
    for poly in shapely.get_parts(geometry):
        if poly.geom_type != "Polygon" or poly.is_empty or poly.area < MIN_RING_AREA_PX2:
            continue
        rings.append(np.asarray(poly.exterior.coords)[:-1])
        for hole in poly.interiors:
            if shapely.Polygon(hole).area >= MIN_RING_AREA_PX2:
                rings.append(np.asarray(hole.coords)[:-1])
    return rings


def rings_to_bezier(rings: list[NDArray[np.float64]]) -> tuple[NDArray[np.float64], tuple[int, ...]]:
    """Closed polygon rings as one Bézier control polygon of straight segments, and its subpath starts."""
    parts: list[NDArray[np.float64]] = []
    starts: list[int] = []
    n = 0
    for ring in rings:
        nxt = np.roll(ring, -1, axis=0)
        seg = np.stack([ring, ring + (nxt - ring) / 3.0, ring + 2.0 * (nxt - ring) / 3.0], axis=1).reshape(-1, 2)
        if parts:
            starts.append(n)
        parts.append(seg)
        n += len(seg)
    return (np.concatenate(parts) if parts else np.zeros((0, 2))), tuple(starts)


@dataclass(frozen=True)
class BooleanPlan:
    """The Boolean strokes of a model, compiled: each stroke's tree with names resolved to indices.

    ``order`` lists the Boolean strokes so that each comes after the Boolean strokes it uses.
    """

    trees: dict[int, Expr]
    refs: dict[int, dict[str, int]]
    order: tuple[int, ...]

    @classmethod
    def build(cls, expressions: Mapping[int, str], ids: Mapping[str, int],
              by_name: Mapping[str, list[int]]) -> BooleanPlan:
        trees, refs = {}, {}
        for i, text in expressions.items():
            tree = parse_expression(text)
            resolved = {}
            for n in names(tree):
                hit = resolve_name(n.name, ids, by_name)
                if isinstance(hit, str):
                    raise TwofoldError(f"Boolean expression {text!r}, column {n.column}: {hit}")
                resolved[n.name] = hit
            trees[i], refs[i] = tree, resolved
        order: list[int] = []
        done: set[int] = set()

        def visit(i: int, path: tuple[int, ...]) -> None:
            if i in done:
                return
            if i in path:  # a checked model has none: `twofold.io.jsonfile` reports cycles with their place
                raise TwofoldError("Boolean expressions form a cycle")
            for j in refs[i].values():
                if j != i and j in trees:
                    visit(j, (*path, i))
            done.add(i)
            order.append(i)

        for i in trees:
            visit(i, ())
        return cls(trees, refs, tuple(order))

    @property
    def operands(self) -> tuple[int, ...]:
        """Every stroke whose outline some expression uses, in index order."""
        return tuple(sorted({j for refs in self.refs.values() for j in refs.values()}))

    def results(self, outlines: Mapping[int, object]) -> dict[int, object]:
        """Shapely geometries of every Boolean stroke in one view, from the operands' outlines."""
        out: dict[int, object] = {}
        for i in self.order:
            refs = self.refs[i]

            def operand(name: str, i: int = i, refs: dict[str, int] = refs) -> object:
                # the stroke itself is its own outline; another stroke is what it draws
                j = refs[name]
                return outlines[i] if j == i else out[j] if j in out else outlines[j]

            out[i] = evaluate(self.trees[i], operand)
        return out


class OutlineBatch:
    """Filled polygons of several posed strokes at once: one flattening, one shapely construction.

    Built once per model from where each stroke's Bézier control points sit in the posed array.
    """

    def __init__(self, strokes: Sequence[int], offsets: Sequence[int], closed: Sequence[bool],
                 per_segment: int) -> None:
        from twofold.io.resample import bernstein

        self.strokes = tuple(strokes)
        gathers, ring_ids = [], []
        for r, i in enumerate(self.strokes):
            start, stop = offsets[i], offsets[i + 1]
            idx = np.arange(start, stop)
            if closed[i]:
                idx = np.append(idx, start)  # the last segment returns to the first point
            segs = (len(idx) - 1) // 3
            gathers.append(idx[3 * np.arange(segs)[:, None] + np.arange(4)])
            ring_ids.append(np.full(segs * per_segment, r))
        self._gather = np.concatenate(gathers) if gathers else np.zeros((0, 4), np.intp)
        self._ring_ids = np.concatenate(ring_ids) if ring_ids else np.zeros(0, np.intp)
        self._basis = bernstein(per_segment)

    def polygons(self, points: NDArray[np.float64]) -> dict[int, object]:
        """Stroke index -> valid shapely geometry of its filled outline, for posed ``points`` (M, 2)."""
        import shapely

        if not self.strokes:
            return {}
        coords = (self._basis @ points[self._gather]).reshape(-1, 2)
        polys = shapely.polygons(shapely.linearrings(coords, indices=self._ring_ids))
        # most outlines do not cross themselves: repair only those that do, as filled areas ("structure")
        bad = ~shapely.is_valid(polys)
        if bad.any():
            polys[bad] = shapely.make_valid(polys[bad], method="structure")
        return dict(zip(self.strokes, polys, strict=True))
