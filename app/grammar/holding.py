"""Resolving the relations of relations.csv on an expressed face, and reporting what acted.

`Holding.hold` runs after the rules (expression.py): it returns the expressed points and, per
relation that acted, the largest movement it made in mm (ExpressedFace.relations_acted).

A relation's bound is gap * S, S the neutral distance of the span named in `of` (spans.csv), or of the row's own two
points. An order relation may have a line at one end (relations.py): it is read where the other point lies across
the axis, and when it gives way its two points there share the move. Every resolution is smooth: a value already clear of its bound by the soft band
(soft * S) is left exactly as it is, and inside the band it is compressed by an exponential
that meets the identity with the same slope, so as intensity rises a point slows down and
never reaches the bound - no jump, no kink.

Relations that move feature points act on the points the rules moved (and the points that
follow them, attachments.csv); what is attached follows their movements too; then the
relations that move wrinkle points act. A relation that moves a feature point never reads a
wrinkle point, so the drawn features cannot jump when a faint wrinkle appears (a wrinkle
relation may jump as its wrinkle appears, at width 0). Rows act in file order, each on the
points as the rows above left them. A soft band compresses again whatever lies in it, so a
row that resolves the same pair a second time (a chain resolved upward after downward) has
none: it only corrects what truly crosses its bound.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Callable, Sequence

import numpy as np

from app.grammar.landmarks import point_index
from app.grammar.relations import Relation


def _op_slots(op: tuple) -> set[int]:
    """The slots a compiled op reads or moves (its points, its line's, those that follow it)."""
    follow = {j for j, _ in op[10 if op[0] == "line" else 8]}
    if op[0] == "line":
        return {op[1], op[2], *op[3], *op[4]} | follow
    return {j for j in op[1:4] if j >= 0} | follow


def _floor(d: float, low: float, band: float) -> float:
    """d kept above `low`: unchanged from low + band up, an exponential approach below (C1)."""
    top = low + band
    if d >= top:
        return d
    if band <= 0.0:
        return low
    return low + band * math.exp((d - top) / band)


class Holding:
    """A face model's relations compiled to flat coordinate slots and resolved with plain floats.

    A face has a few dozen relations, most of them clear of their bounds: a Python comparison
    on a float is cheaper than a NumPy call on so few numbers.
    """

    def __init__(self, relations: list[Relation], curve_points: set[str],
                 attached: Sequence[tuple[int, int, float, tuple[float, float]]] = ()) -> None:
        """`attached`: (point, anchor, weight, (x mask, y mask)) rows, as the attachments follow."""
        index = point_index()
        self.curve_points = frozenset(curve_points)
        slots: dict[int, int] = {}

        def slot(point: str, axis: int) -> int:
            return slots.setdefault(2 * index[point] + axis, len(slots))

        self.relations = tuple(relations)
        ops = []
        span_a, span_b = [], []
        for r in relations:
            ax = r.axis
            if r.of is not None:
                span_a.append(2 * index[r.of[0]] + r.of[2])
                span_b.append(2 * index[r.of[1]] + r.of[2])
            else:
                span_a.append(2 * index[r.a] + ax)
                span_b.append(2 * index[r.b or r.a] + ax)
            follow = tuple((slot(p, ax), w) for p, w in r.follow)
            if r.line_end:
                # (line, the point's slot on the axis and across it, the line's slots on the axis and
                # across it, which end the line is, what moves, ...)
                point = r.b if r.line_end == "a" else r.a
                on_axis = tuple(slot(p, ax) for p in r.line)
                across = tuple(slot(p, 1 - ax) for p in r.line)
                ops.append(("line", slot(point, ax), slot(point, 1 - ax), on_axis, across, r.line_end, r.moves,
                            r.sign, r.gap, r.soft, follow, r.name, len(ops)))
                continue
            moves = (r.of is not None) if r.kind == "between" else r.moves  # between: is the margin in mm?
            ops.append((r.kind, slot(r.a, ax), slot(r.b, ax) if r.b else -1,
                        slot(r.moves, ax) if r.kind == "between" else -1, moves, r.sign, r.gap, r.soft,
                        follow, r.name, len(ops)))
        self.ops = tuple(ops)
        # The dependents of each slot among the slots: where a moved anchor takes an attached point.
        deps: dict[int, list[tuple[int, float]]] = {}
        for point, anchor, weight, mask in attached:
            for ax in (0, 1):
                src, dst = slots.get(2 * anchor + ax), slots.get(2 * point + ax)
                if src is not None and dst is not None and mask[ax]:
                    deps.setdefault(src, []).append((dst, weight))
        self._deps = {k: tuple(v) for k, v in deps.items()}
        # anchor coordinate -> (attached point's coordinate, weight)
        attached_flat: dict[int, list[tuple[int, float]]] = {}
        for point, anchor, weight, mask in attached:
            for ax in (0, 1):
                if mask[ax]:
                    attached_flat.setdefault(2 * anchor + ax, []).append((2 * point + ax, weight))
        self._attached = {k: tuple(v) for k, v in attached_flat.items()}
        self.slots = np.array(sorted(slots, key=slots.get), dtype=np.intp)
        self._slot_list = self.slots.tolist()
        self.span_a = np.array(span_a, dtype=np.intp)
        self.span_b = np.array(span_b, dtype=np.intp)
        self.clear = np.array([r.gap + r.soft for r in relations])
        # The slots whose neutral value an op reads (a limit's point, both points that give way):
        # a few, kept per identity as a dict where a list of every slot would be ~120 floats.
        self._base_slots = sorted({op[1] for op in ops if op[0] == "limit"} |
                                  {j for op in ops if op[0] == "order" and op[4] == "both" for j in op[1:3]})
        self._base_flat = self.slots[self._base_slots]  # their flat coordinates
        self.feature_ops = tuple(op for op, r in zip(self.ops, relations) if not r.wrinkle)
        self._outline_ops: tuple[tuple, ...] = ()
        self._outline_slots: tuple[int, ...] = ()
        self._outline_flat = np.zeros(0, dtype=np.intp)
        self._outline_position: dict[int, int] = {}
        self.outline_coordinates: tuple[int, ...] = ()
        self._by_list: dict[int, tuple[list, tuple[tuple[tuple, ...], tuple[tuple, ...]]]] = {}
        self._by_neutral: dict[int, tuple[np.ndarray, tuple]] = {}
        self._by_names: dict[tuple[str, ...], tuple[tuple[tuple, ...], tuple[tuple, ...]]] = {}

    def active(self, curves: list) -> tuple[tuple[tuple, ...], tuple[tuple, ...]]:
        """The feature and the wrinkle ops that act for a face drawing these curves: those whose
        points are all drawn (a point no curve draws, such as a helper point, is always there).

        Derivations that draw nothing at random hand out the same curve list every time, so
        the list itself is the first key (kept alive beside its entry, so its id stays its own).
        """
        hit = self._by_list.get(id(curves))
        if hit is not None and hit[0] is curves:
            return hit[1]
        names = tuple(c.name for c in curves)
        ops = self._by_names.get(names)
        if ops is None:
            drawn = {p for c in curves for p in c.points}
            acting = [(op, r) for op, r in zip(self.ops, self.relations)
                      if (set(r.points()) & self.curve_points) <= drawn]
            ops = (tuple(op for op, r in acting if not r.wrinkle), tuple(op for op, r in acting if r.wrinkle))
            if len(self._by_names) < 4096:
                self._by_names[names] = ops
        if len(self._by_list) < 4096:
            self._by_list[id(curves)] = (curves, ops)
        return ops

    def hold(self, neutral: np.ndarray, delta: np.ndarray, curves: list,
             follow: Callable[[np.ndarray], np.ndarray]) -> tuple[np.ndarray, dict[str, float]]:
        """(expressed points, relation -> the largest movement it made in mm) for the rules' `delta`.

        Points that follow others (attachments.csv) follow the rules' movement first; the
        feature relations act; everything attached follows their movements too; then the
        wrinkle relations act.
        """
        feature_ops, wrinkle_ops = self.active(curves)
        scale, clear, base = self._neutral(neutral)
        acted: dict[str, float] = {}
        points = neutral + follow(delta)
        flat_p = points.reshape(-1)
        vals = flat_p.take(self.slots).tolist()
        moved = self._run(feature_ops, vals, scale, clear, base, acted)
        if moved:
            # The attachments, for the few points the relations moved (cheaper than follow()).
            acc: dict[int, float] = {}
            for j, d in moved.items():
                f = self._slot_list[j]
                acc[f] = acc.get(f, 0.0) + d
                for k, w in self._attached.get(f, ()):
                    acc[k] = acc.get(k, 0.0) + w * d
            for k, d in acc.items():  # a few points: scalar adds beat lists made into arrays
                flat_p[k] += d
        if wrinkle_ops:
            vals = flat_p.take(self.slots).tolist()
            self._apply(self._run(wrinkle_ops, vals, scale, clear, base, acted), vals, flat_p)
        return points, acted

    def set_outline(self, outline: set[str]) -> None:
        """Name the head outline's points, so hold_outline runs the relations that move them."""
        moving = [k for k, r in enumerate(self.relations) if not r.wrinkle and
                  ({*r.moved(), *(p for p, _ in r.follow)}) & outline]
        self._outline_ops = tuple(self.ops[k] for k in moving)
        # The few slots those ops read or move (and the points attached to them): all hold_outline gathers.
        touched = {j for op in self._outline_ops for j in _op_slots(op)}
        touched |= {k for j in touched for k, _ in self._deps.get(j, ())}
        self._outline_slots = tuple(sorted(touched))
        self._outline_flat = self.slots[list(self._outline_slots)]
        self._outline_position = {j: i for i, j in enumerate(self._outline_slots)}
        # The flat coordinates (2 * point + axis) hold_outline reads and moves, in its order.
        self.outline_coordinates = tuple(self._outline_flat.tolist())

    def hold_outline(self, neutral: np.ndarray, delta: np.ndarray) -> dict[str, float]:
        """Only the relations that move the head outline (the chin's), on neutral + delta (delta takes
        their movements in place): what framing a prototype needs. The lip relations above them move a
        prototype's lower lip by a fraction of a millimetre at most, so they are left out here."""
        rows = [delta.reshape(-1).tolist()]
        acted = self.hold_outline_rows(neutral, rows, self.outline_coordinates)[0]
        delta.flat[:] = rows[0]
        return acted

    def hold_outline_rows(self, neutral: np.ndarray, rows: list[list[float]],
                          columns: Sequence[int]) -> list[dict[str, float]]:
        """`hold_outline` on each of some rows of movements, Python floats (each takes its movements in
        place): framing holds every prototype of an identity, with `columns` the place of each of
        `outline_coordinates` in a row (framing moves only the few coordinates it reads).

        The few values read are added as Python floats, the same IEEE sums an array's add makes."""
        scale, clear, base = self._neutral(neutral)
        start, slots = neutral.reshape(-1).take(self._outline_flat).tolist(), self._outline_slots
        out = []
        for row in rows:
            # The ops read and move slots by number: a dict of the few they touch serves as the list of all.
            vals = dict(zip(slots, map(operator.add, start, map(row.__getitem__, columns))))
            acted: dict[str, float] = {}
            for j, d in self._run(self._outline_ops, vals, scale, clear, base, acted).items():
                row[columns[self._outline_position[j]]] += d
            out.append(acted)
        return out

    def _neutral(self, neutral: np.ndarray) -> tuple[list[float], list[float], dict[int, float]]:
        """Per op its scale S and its clear distance (gap + soft) * S; the neutral values of the slots
        the ops read by slot.

        They depend on the identity alone: a game shows one character's many expressions, so the
        last few hundred identities' values are kept, keyed by their (read-only, cached) neutral
        array, which the entry holds so its id stays its own.
        """
        hit = self._by_neutral.get(id(neutral))
        if hit is not None and hit[0] is neutral:
            return hit[1]
        flat_n = neutral.reshape(-1)
        scale = np.abs(flat_n.take(self.span_a) - flat_n.take(self.span_b))
        base = dict(zip(self._base_slots, flat_n.take(self._base_flat).tolist()))
        out = (scale.tolist(), (scale * self.clear).tolist(), base)
        if not neutral.flags.writeable:
            if len(self._by_neutral) >= 512:
                self._by_neutral.pop(next(iter(self._by_neutral)))
            self._by_neutral[id(neutral)] = (neutral, out)
        return out

    def _apply(self, moved: dict[int, float], vals: list[float], target: np.ndarray) -> None:
        slots = self._slot_list
        for j, d in moved.items():
            target[slots[j]] += d

    def _run(self, ops: tuple[tuple, ...], vals: list[float], scale: list[float], clear: list[float],
             base: dict[int, float], acted: dict[str, float]) -> dict[int, float]:
        """Resolve the ops in order on `vals`; slot -> the movement the relations gave it.

        A moved point's dependents (points attached to it, attachments.csv) move with it in
        `vals`, so later relations read them where they will be drawn; their own movement is
        left to the attachments, applied after.
        """
        moved: dict[int, float] = {}
        deps = self._deps

        def shift(j: int, d: float) -> None:
            vals[j] += d
            moved[j] = moved.get(j, 0.0) + d
            for k, w in deps.get(j, ()):
                vals[k] += w * d

        line = self._line
        for op in ops:
            kind, ia, ib = op[0], op[1], op[2]
            if kind == "line":
                c = line(op, vals, scale, clear, shift)
                if c and c > acted.get(op[11], 0.0):  # c is 0 when clear, and never negative
                    acted[op[11]] = c
                continue
            if kind == "order":
                sign = op[5]
                d = (vals[ib] - vals[ia]) * sign
                if d >= clear[op[10]]:
                    continue
                _, _, _, _, moves, _, gap, soft, follow, name, k = op
                s = scale[k]
                c = _floor(d, gap * s, soft * s) - d
                step = c * sign
                if moves == "b":
                    shift(ib, step)
                elif moves == "a":
                    shift(ia, -step)
                    step = -step
                elif moves == "both":
                    # Each point gives way in proportion to how far it moved toward the other.
                    eps = 0.02 * s + 1e-9
                    ma = max(0.0, (vals[ia] - base[ia]) * sign)
                    mb = max(0.0, (base[ib] - vals[ib]) * sign)
                    fa = (ma + eps) / (ma + mb + 2 * eps)
                    shift(ia, -step * fa)
                    shift(ib, step * (1.0 - fa))
                    c *= max(fa, 1.0 - fa)
            elif kind == "limit":
                _, _, _, _, _, sign, gap, soft, follow, name, k = op
                s = scale[k]
                d = gap * s - (vals[ia] - base[ia]) * sign
                if d >= soft * s:
                    continue
                c = _floor(d, 0.0, soft * s) - d
                step = -c * sign
                shift(ia, step)
            else:  # between
                _, _, _, ip, in_mm, _, gap, soft, follow, name, k = op
                lo = vals[ia]
                width = vals[ib] - lo
                if width <= 1e-9:
                    continue
                if in_mm:
                    gap = min(gap * scale[k] / width, 0.5 - soft)
                t = (vals[ip] - lo) / width
                if gap + soft <= t <= 1.0 - gap - soft:
                    continue
                step = (1.0 - _floor(1.0 - _floor(t, gap, soft), gap, soft) - t) * width
                shift(ip, step)
                c = abs(step)
            for j, w in follow:
                shift(j, w * step)
            if c > acted.get(name, 0.0):
                acted[name] = c
        return moved

    @staticmethod
    def _line(op: tuple, vals: list[float], scale: list[float], clear: list[float],
              shift: Callable[[int, float], None]) -> float:
        """An order relation with a line at one end: the line's value where the point lies across the
        axis, on the piece between the two line points either side of it; beyond the line, at its point
        nearest across, receding at 45 degrees (the relation lets go as the point leaves the line behind,
        without a jump). Returns the largest movement it made (0 when clear)."""
        _, ip, iu, line_v, line_u, end, moves, sign, gap, soft, follow, name, k = op
        u = vals[iu]
        n = len(line_u)
        i, t, beyond = -1, 0.0, 0.0
        # The piece whose ends lie either side of u: each line point read once, compared in
        # place (min and max as builtins cost more than the comparisons they make).
        u1 = vals[line_u[0]]
        for j in range(n - 1):
            u0, u1 = u1, vals[line_u[j + 1]]
            if (u0 <= u <= u1 or u1 <= u <= u0) and u0 != u1:
                i, t = j, (u - u0) / (u1 - u0)
                break
        if i < 0:
            gaps = [abs(u - vals[j]) for j in line_u]
            j = gaps.index(min(gaps))
            i, t, beyond = (j, 0.0, gaps[j]) if j < n - 1 else (n - 2, 1.0, gaps[j])
        # (1 - t) * v0 + t * v1, not v0 + t * (v1 - v0): at a line's point it reads that point exactly.
        at = (1.0 - t) * vals[line_v[i]] + t * vals[line_v[i + 1]]
        d = ((vals[ip] - at) * sign if end == "a" else (at - vals[ip]) * sign) + beyond
        if d >= clear[k]:
            return 0.0
        s = scale[k]
        c = _floor(d, gap * s, soft * s) - d
        # The moving end's step along the axis (the point, or the line there; "follow" as b would).
        step = -c * sign if moves == "a" else c * sign
        if moves == end:
            # The line's two points share the move by their weights, least-squares: the line moves by
            # exactly `step` at the place read.
            norm = (1.0 - t) ** 2 + t ** 2
            for j, w in ((i, 1.0 - t), (i + 1, t)):
                if w:
                    shift(line_v[j], step * w / norm)
            c *= max(t, 1.0 - t) / norm
        elif moves != "follow":
            shift(ip, step)
        for j, w in follow:
            shift(j, w * step)
        return c
