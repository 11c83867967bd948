"""Sampling a consistent set of measurements within one SD of their means.

Paper section 3.4.1: each measurement is drawn at random within one standard deviation of
its mean. Drawing them independently breaks the relations between them (ex-ex must equal
en-en + 2 en-ex; n-gn must equal n-sn + sn-sto + sto-gn), and the published means do not
even satisfy those relations (Farkas' en-ex is a 3D distance, longer than its frontal
projection). Like DeCarlo et al. (1998), the sampled set is adapted to the constraints, here
exactly and without rejection:

- a `split` measurement T = a + c*b is drawn first, from its truncated normal restricted to
  the values its parts can reach (each part within its own +-1 SD);
- then `a` is drawn from its truncated normal restricted to the values that leave the
  remainder b = (T - a) / c inside b's reachable range;
- b is the remainder (and is split in turn if it is itself a split).

Every drawn value is the inverse-CDF image of one uniform from the stream named
`measure:<name>`, so a face's measurements depend only on its seed and the data, and the
"central" identity (every uniform at 0.5) is a well-defined mean face.
"""

from __future__ import annotations

import math
import operator
from dataclasses import dataclass
from math import erf
from statistics import NormalDist

import numpy as np
from scipy.special import ndtr, ndtri

from app.errors import DataError
from app.grammar.norms import Anthropometry, Measurement, Norm
from app.grammar.seeding import Streams, stream_keys

_STD = NormalDist()
_SQRT2 = math.sqrt(2.0)  # as NormalDist.cdf divides by it
INF = math.inf


class SamplingError(DataError):
    """The norms make a relation impossible to satisfy within one SD."""


@dataclass(frozen=True)
class _Split:
    total: int  # index of T in the value vector
    part: int  # index of a
    remainder: int  # index of b
    c_part: float
    c_rem: float


def _truncnorm_batch(u: np.ndarray, mean: float, sd: float, lo, hi) -> np.ndarray:
    a, b = ndtr((np.asarray(lo) - mean) / sd), ndtr((np.asarray(hi) - mean) / sd)
    return mean + sd * ndtri(a + u * (b - a))


class MeasurementSampler:
    """Compiled sampler for one profile: `sample(streams)` -> all measurement values."""

    def __init__(self, anthropometry: Anthropometry, profile: str) -> None:
        ms = anthropometry.measurements
        self.profile = profile
        self.norms: dict[str, Norm] = anthropometry.profiles[profile]
        self.names: tuple[str, ...] = tuple(ms)
        self.index = {n: i for i, n in enumerate(self.names)}
        self._ranges = {n: self._range(ms, n) for n in self.names if ms[n].role != "derived"}
        parts = {p for m in ms.values() if m.role == "split" and m.formula for p in m.formula.coef}
        self._roots = [n for n in self.names if ms[n].role in ("sampled", "split") and n not in parts]
        self._independent = [n for n in self._roots if ms[n].role == "sampled"]
        self._split_roots = [n for n in self._roots if ms[n].role == "split"]
        self._drawn = [n for n in self.names if n in self.norms]  # every value that reads a stream
        self._keys = stream_keys([f"measure:{n}" for n in self._drawn])
        self._splits = {n: self._compile_split(ms[n]) for n in self.names if ms[n].role == "split"}
        self._derived = [(self.index[m.name], [(self.index[k], c) for k, c in m.formula.coef.items()], m.formula.const)
                         for m in ms.values() if m.role == "derived" and m.formula is not None]
        self._prepare_independent()

    def _range(self, ms: dict[str, Measurement], name: str) -> tuple[float, float]:
        """The values `name` can take with every measurement within +-1 SD (split parts included)."""
        lo, hi = self.norms[name].bounds if name in self.norms else (-INF, INF)
        m = ms[name]
        if m.role == "split" and m.formula is not None:
            reach = [self._range(ms, p) for p in m.formula.coef]
            coefs = list(m.formula.coef.values())
            lo = max(lo, sum(c * r[0] for c, r in zip(coefs, reach)))
            hi = min(hi, sum(c * r[1] for c, r in zip(coefs, reach)))
        if not lo <= hi:
            raise SamplingError(f"profile {self.profile}: {name} cannot satisfy its relation within one SD "
                                f"(reachable range is empty)")
        return lo, hi

    def _compile_split(self, m: Measurement) -> _Split:
        (a, ca), (b, cb) = list(m.formula.coef.items())
        return _Split(self.index[m.name], self.index[a], self.index[b], ca, cb)

    def _prepare_independent(self) -> None:
        idx = [self._drawn.index(n) for n in self._independent]
        norms = [self.norms[n] for n in self._independent]
        self._ind_u = np.array(idx, dtype=np.intp)
        self._ind_out = np.array([self.index[n] for n in self._independent], dtype=np.intp)
        self._ind_out_list = self._ind_out.tolist()
        self._ind_mean = np.array([n.mean for n in norms])
        self._ind_sd = np.array([n.sd for n in norms])
        # Python floats: a NumPy scalar operand is converted to an array on every call.
        self._ind_cdf_lo = float(ndtr(-1.0))
        self._ind_cdf_span = float(ndtr(1.0) - ndtr(-1.0))
        # Per independent value: (its place, its uniform's place, mean, SD), for the Python-float steps.
        self._ind_steps = tuple(zip(self._ind_out_list, idx, self._ind_mean.tolist(), self._ind_sd.tolist()))
        self._u_pos = {n: i for i, n in enumerate(self._drawn)}
        # A relation's root is drawn from a range fixed per profile: its CDF bounds are too. Each
        # root's splits, in the order `_split` visits them, with the constants each step reads.
        self._root_steps = []
        for name in self._split_roots:
            (lo, hi), norm = self._ranges[name], self.norms[name]
            cdf = (_STD.cdf((lo - norm.mean) / norm.sd), _STD.cdf((hi - norm.mean) / norm.sd))
            self._root_steps.append((self.index[name], norm.mean, norm.sd, *cdf, self._u_pos[name],
                                     tuple(self._split_steps(name))))
        # A derived value's terms as (indices, coefficients), for one map over the values; with one or
        # two terms, as (index, coefficient) pairs for a plain loop (see `_values`).
        self._derived_terms = [(out, tuple(i for i, _ in terms), tuple(c for _, c in terms),
                                tuple(terms) if len(terms) <= 2 else None, const)
                               for out, terms, const in self._derived]

    def _split_steps(self, name: str) -> list[tuple]:
        """The splits under `name` (itself first), depth first: a part's own splits before the
        remainder's, as `_split_batch` visits them; each as the constants its step reads."""
        s = self._splits[name]
        part, rem = self.names[s.part], self.names[s.remainder]
        norm = self.norms[part]
        steps = [(s.total, s.part, s.remainder, s.c_part, s.c_rem, *self._ranges[part], *self._ranges[rem],
                  norm.mean, norm.sd, self._u_pos[part])]
        for sub in (part, rem):
            if sub in self._splits:
                steps += self._split_steps(sub)
        return steps

    def uniforms(self, streams: Streams) -> np.ndarray:
        return streams.uniforms_for_keys(self._keys)

    def relations(self) -> list[tuple[tuple[str, ...], tuple[str, ...]]]:
        """Per relation (a split root): (the measurements it draws from their streams, all it sets)."""
        out = []
        for root in self._split_roots:
            drawn, members, todo = [root], [], [root]
            while todo:
                name = todo.pop(0)
                members.append(name)
                if name in self._splits:
                    s = self._splits[name]
                    drawn.append(self.names[s.part])
                    todo += [self.names[s.part], self.names[s.remainder]]
            out.append((tuple(drawn), tuple(members)))
        return out

    @property
    def stream_names(self) -> tuple[str, ...]:
        """The measurement each column of `uniforms` feeds (stream 'measure:<name>')."""
        return tuple(self._drawn)

    def sample(self, streams: Streams) -> np.ndarray:
        return self.from_uniforms(self.uniforms(streams))

    def central(self) -> np.ndarray:
        """The mean face: every stream's uniform at 0.5 (each conditional median)."""
        return self.from_uniforms(np.full(len(self._drawn), 0.5))

    def from_uniforms(self, u: np.ndarray) -> np.ndarray:
        return np.array(self._values(u))

    def sample_values(self, streams: Streams) -> list[float]:
        """`sample` as Python floats (what a dict of the measurements is made of)."""
        return self._values(self.uniforms(streams))

    def _values(self, u: np.ndarray) -> list[float]:
        # A face's values are a few dozen scalars: Python floats do the same IEEE arithmetic as NumPy's
        # arrays, without a NumPy call per step. The independent values' inverse CDF is scipy's, in one call.
        v, uu, inv_cdf = [0.0] * len(self.names), u.tolist(), _STD.inv_cdf
        cdf_lo, cdf_span = self._ind_cdf_lo, self._ind_cdf_span
        z = ndtri([cdf_lo + uu[p] * cdf_span for _, p, _, _ in self._ind_steps]).tolist()
        for (i, _, mean, sd), z_i in zip(self._ind_steps, z):
            v[i] = mean + sd * z_i
        for out, mean, sd, a, b, pos, steps in self._root_steps:
            v[out] = mean + sd * inv_cdf(a + uu[pos] * (b - a))
            # Each split, as `_split_batch` resolves it, with Python floats.
            for total_i, part, remainder, c_part, c_rem, plo, phi, rlo, rhi, p_mean, p_sd, p_pos in steps:
                total = v[total_i]
                lo = max(plo, (total - c_rem * rhi) / c_part)
                hi = min(phi, (total - c_rem * rlo) / c_part)
                # The part's truncated normal, mean + sd * inv_cdf(a + u (b - a)) with a and b the CDF
                # at its bounds: NormalDist.cdf's own expression (Python 3.11 to 3.13) written out,
                # where the standard normal's mean 0 and SD 1 change nothing: no call per bound.
                p_lo = 0.5 * (1.0 + erf((lo - p_mean) / p_sd / _SQRT2))
                p_hi = 0.5 * (1.0 + erf((hi - p_mean) / p_sd / _SQRT2))
                v[part] = p_mean + p_sd * inv_cdf(p_lo + uu[p_pos] * (p_hi - p_lo))
                v[remainder] = (total - c_part * v[part]) / c_rem
        get = v.__getitem__
        for out, idx, coef, pairs, const in self._derived_terms:
            if pairs is None:
                v[out] = const + sum(map(operator.mul, coef, map(get, idx)))
                continue
            # sum()'s own additions, written out: from 0.0, in order (for one or two terms every
            # Python's sum() gives exactly this; 3.12's compensated sum() can differ from it for more).
            total = 0.0
            for i, c in pairs:
                total += c * v[i]
            v[out] = const + total
        return v

    def from_uniforms_batch(self, u: np.ndarray, relations_only: bool = False) -> np.ndarray:
        """`from_uniforms` for many faces at once: (N, streams) uniforms -> (N, measurements) values.

        The same arithmetic in arrays (scipy's normal CDF where the scalar path uses Python's):
        equal to `from_uniforms` to about 1e-12 mm, for statistics over many seeds. With
        `relations_only`, only the measurements in relations are computed (the others are 0).
        """
        u = np.atleast_2d(u)
        values = np.zeros((u.shape[0], len(self.names)))
        if not relations_only:
            values[:, self._ind_out] = self._ind_mean + self._ind_sd * ndtri(
                self._ind_cdf_lo + u[:, self._ind_u] * self._ind_cdf_span)
        for name in self._split_roots:
            lo, hi = self._ranges[name]
            norm = self.norms[name]
            values[:, self.index[name]] = _truncnorm_batch(u[:, self._u_pos[name]], norm.mean, norm.sd, lo, hi)
            self._split_batch(name, values, u)
        if not relations_only:
            for out, terms, const in self._derived:
                values[:, out] = const + sum(c * values[:, i] for i, c in terms)
        return values

    def _split_batch(self, name: str, values: np.ndarray, u: np.ndarray) -> None:
        s = self._splits[name]
        part, rem = self.names[s.part], self.names[s.remainder]
        total = values[:, s.total]
        rlo, rhi = self._ranges[rem]
        plo, phi = self._ranges[part]
        lo = np.maximum(plo, (total - s.c_rem * rhi) / s.c_part)
        hi = np.minimum(phi, (total - s.c_rem * rlo) / s.c_part)
        norm = self.norms[part]
        values[:, s.part] = _truncnorm_batch(u[:, self._u_pos[part]], norm.mean, norm.sd, lo, hi)
        values[:, s.remainder] = (total - s.c_part * values[:, s.part]) / s.c_rem
        for sub in (part, rem):
            if sub in self._splits:
                self._split_batch(sub, values, u)

    def as_dict(self, values: np.ndarray) -> dict[str, float]:
        return dict(zip(self.names, values.tolist()))
