"""A face's seed, split into named random streams.

Every random choice a face makes (a measurement, an OR branch, a variant) reads its own
stream, named after what it decides. A stream is a pure function of (seed, name): adding a
new random choice adds a new name and cannot reshuffle the existing ones, and nothing
depends on the order in which choices are made.

The streams are counter-based: a stream's k-th uniform is SplitMix64 applied to the seed,
the stream's 64-bit key (BLAKE2b of its name) and k. This is plain integer arithmetic, so
the values are the same on every platform and every NumPy version, and a whole face's
uniforms come from one vectorized call. `generator(name)` gives a full NumPy Generator
for the rare choice that needs one.
"""

from __future__ import annotations

import hashlib
import numbers
from functools import lru_cache

import numpy as np

from app.errors import InputError

SEED_MAX = 2**63 - 1


def _constant(value: int) -> np.ndarray:
    """A uint64 constant as a read-only 0-d array: an array operand costs a ufunc less than a
    NumPy scalar, which is converted on every call (a face's uniforms take two dozen calls)."""
    out = np.array(value, dtype=np.uint64)
    out.setflags(write=False)
    return out


_GOLDEN = _constant(0x9E3779B97F4A7C15)
_M1 = _constant(0xBF58476D1CE4E5B9)
_M2 = _constant(0x94D049BB133111EB)


class SeedError(InputError):
    """The seed is not an integer in 0..2^63-1 nor a non-empty string."""


def normalize_seed(seed: int | str) -> int:
    """An integer seed as given, or a string hashed (SHA-256, first 63 bits) into one."""
    if type(seed) is int and 0 <= seed <= SEED_MAX:  # the common case, before the ABC checks
        return seed
    if isinstance(seed, bool):
        raise SeedError(f"seed must be an integer 0..{SEED_MAX} or a string, not a boolean")
    if isinstance(seed, numbers.Integral):
        seed = int(seed)
        if not 0 <= seed <= SEED_MAX:
            raise SeedError(f"seed {seed} is out of range; expected an integer 0..{SEED_MAX} or a string")
        return seed
    if isinstance(seed, str):
        if not seed:
            raise SeedError("seed is an empty string; expected an integer 0..2^63-1 or a non-empty string")
        digest = hashlib.sha256(seed.encode("utf-8")).digest()
        return int.from_bytes(digest[:8], "big") >> 1
    raise SeedError(f"seed must be an integer 0..{SEED_MAX} or a non-empty string, not {type(seed).__name__}")


@lru_cache(maxsize=4096)
def stream_key(name: str) -> int:
    """The 64-bit key of a stream name (stable: BLAKE2b, not Python's salted hash)."""
    return int.from_bytes(hashlib.blake2b(name.encode("utf-8"), digest_size=8).digest(), "little")


def stream_keys(names: list[str] | tuple[str, ...]) -> np.ndarray:
    """Keys for many names, to precompute once where a hot path reads the same streams."""
    return np.array([stream_key(n) for n in names], dtype=np.uint64)


_SHIFTS = tuple(_constant(k) for k in (30, 27, 31, 11))
_add, _xor, _mul, _shift = np.add, np.bitwise_xor, np.multiply, np.right_shift


def _splitmix64(z: np.ndarray, scratch: np.ndarray) -> np.ndarray:
    """SplitMix64's finalizer on a fresh uint64 array, in place (the array is returned).

    uint64 arithmetic wraps modulo 2^64 by itself, so no mask is needed, and NumPy does not
    warn about overflow in array arithmetic (only in scalar arithmetic); the shifts go to a
    scratch array, so a face's ~100 uniforms cost a dozen ufunc calls and no allocation. The
    ufuncs are called with their output as a positional argument: the cheapest call there is
    (an in-place operator, or `out=`, costs a tenth of a microsecond more on a few dozen values).
    """
    s30, s27, s31, _ = _SHIFTS
    _add(z, _GOLDEN, z)
    _xor(z, _shift(z, s30, scratch), z)
    _mul(z, _M1, z)
    _xor(z, _shift(z, s27, scratch), z)
    _mul(z, _M2, z)
    _xor(z, _shift(z, s31, scratch), z)
    return z


def _splitmix64_int(z: int) -> int:
    """The scalar twin of `_splitmix64`, in Python integers (faster for one value)."""
    z = (z + 0x9E3779B97F4A7C15) & 0xFFFFFFFFFFFFFFFF
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & 0xFFFFFFFFFFFFFFFF
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & 0xFFFFFFFFFFFFFFFF
    return z ^ (z >> 31)


def _to_unit(bits: np.ndarray, scratch: np.ndarray) -> np.ndarray:
    # 53 high bits -> [0, 1); +0.5 ulp keeps values strictly inside (0, 1) for inverse CDFs. The
    # add converts the integers to float64 itself (exactly: they are below 2^53), one call for two.
    unit = _add(_shift(bits, _SHIFTS[3], scratch), 0.5)
    return _mul(unit, 1.0 / 9007199254740992.0, unit)


class Streams:
    """The named random streams of one face."""

    __slots__ = ("_mix", "seed")

    def __init__(self, seed: int | str) -> None:
        # A normalized seed (what IdentitySpec holds) is taken as it is, so that a request
        # normalizes its seed once; anything else goes through normalize_seed.
        self.seed = seed if type(seed) is int and 0 <= seed <= SEED_MAX else normalize_seed(seed)
        # The seed mixed once, XORed into every stream key: a Python int, which a uint64 array
        # takes as an operand of its own type (NEP 50) and the scalar paths use as it is.
        self._mix = _splitmix64_int(self.seed)

    def uniforms_for_keys(self, keys: np.ndarray, index: int = 0) -> np.ndarray:
        """The `index`-th uniform in (0, 1) of each stream whose key is given (vectorized)."""
        z = keys ^ self._mix
        scratch = np.empty_like(z)
        _splitmix64(z, scratch)
        if index:
            z += np.uint64((index * 0x9E3779B97F4A7C15) & 0xFFFFFFFFFFFFFFFF)
        return _to_unit(_splitmix64(z, scratch), scratch)

    def uniforms(self, name: str, count: int) -> np.ndarray:
        """The first `count` uniforms of one stream."""
        z = np.full(count, stream_key(name) ^ self._mix, dtype=np.uint64)
        scratch = np.empty_like(z)
        _splitmix64(z, scratch)
        z += np.arange(count, dtype=np.uint64) * _GOLDEN
        return _to_unit(_splitmix64(z, scratch), scratch)

    def uniform(self, name: str, index: int = 0) -> float:
        """One uniform in (0, 1) from the named stream (equal to `uniforms_for_keys`)."""
        z = _splitmix64_int(stream_key(name) ^ self._mix)
        z = _splitmix64_int((z + index * 0x9E3779B97F4A7C15) & 0xFFFFFFFFFFFFFFFF)
        return ((z >> 11) + 0.5) * (1.0 / 9007199254740992.0)

    def generator(self, name: str) -> np.random.Generator:
        """A NumPy Generator for the named stream, for choices that need a full generator."""
        seq = np.random.SeedSequence(entropy=self.seed, spawn_key=(stream_key(name),))
        return np.random.Generator(np.random.PCG64(seq))
