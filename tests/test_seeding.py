"""Seeds and named random streams: a face's randomness is a pure function of (seed, stream name)."""

from __future__ import annotations

import numpy as np
import pytest

from app.grammar.seeding import SEED_MAX, SeedError, Streams, normalize_seed

# Computed once and pinned: the streams are integer arithmetic, so these are exact on every platform.
PINNED_UNIFORMS = [
    (0, "a", 0, 0.5190062823105495),
    (0, "a", 2, 0.13835766831181945),
    (7, "measure:en_en", 0, 0.7694584001159332),
    (7, "measure:en_en", 5, 0.9250146726414694),
    (2**63 - 1, "profile", 0, 0.17273938301737174),
    (2**63 - 1, "or:face", 1, 0.05423664661120603),
    (12345, "", 0, 0.014465557755562186),
    ("alice", "profile", 0, 0.47197928600315525),
]


@pytest.mark.parametrize(("seed", "name", "index", "expected"), PINNED_UNIFORMS)
def test_pinned_uniforms(seed: int | str, name: str, index: int, expected: float) -> None:
    assert Streams(seed).uniform(name, index) == expected


@pytest.mark.parametrize(("seed", "name", "index", "expected"), PINNED_UNIFORMS)
def test_uniforms_agrees_with_uniform(seed: int | str, name: str, index: int, expected: float) -> None:
    """The vectorized reader gives the same k-th value as the scalar one."""
    assert Streams(seed).uniforms(name, index + 1)[index] == expected


@pytest.mark.parametrize(
    ("text", "expected"),
    [("alice", 1579641300545110103), ("Alice", 2153433317139948230), ("é", 2687710815487386025)],
)
def test_string_seeds_hash_stably(text: str, expected: int) -> None:
    assert normalize_seed(text) == expected
    assert 0 <= normalize_seed(text) <= SEED_MAX
    assert Streams(text).seed == expected


def test_string_seed_equals_its_integer() -> None:
    """A string seed is only a name for its hashed integer: both give the same streams."""
    n = normalize_seed("alice")
    assert Streams("alice").uniforms("x", 8).tolist() == Streams(n).uniforms("x", 8).tolist()


@pytest.mark.parametrize("seed", [0, 1, 2**32, SEED_MAX])
def test_integer_seeds_in_range_are_kept(seed: int) -> None:
    assert normalize_seed(seed) == seed
    assert Streams(seed).seed == seed


_RANGE_TEXTS = (f"0..{SEED_MAX}", "0..2^63-1")


@pytest.mark.parametrize(
    "seed",
    [
        -1,
        2**63,
        True,
        False,
        "",
        1.5,
        None,
    ],
)
def test_bad_seeds_are_rejected_with_the_allowed_range(seed: object) -> None:
    with pytest.raises(SeedError) as info:
        normalize_seed(seed)  # type: ignore[arg-type]
    assert any(text in str(info.value) for text in _RANGE_TEXTS), str(info.value)


@pytest.mark.parametrize("seed", [-1, 2**63, True, 1.5, ""])
def test_bad_seeds_are_rejected_by_streams(seed: object) -> None:
    with pytest.raises(SeedError):
        Streams(seed)  # type: ignore[arg-type]


@pytest.mark.parametrize("seed", [0, 7, SEED_MAX, "alice"])
def test_streams_do_not_depend_on_reading_order(seed: int | str) -> None:
    a_first = Streams(seed)
    a = a_first.uniforms("a", 16).tolist()
    b = a_first.uniforms("b", 16).tolist()
    b_first = Streams(seed)
    b2 = b_first.uniforms("b", 16).tolist()
    a2 = b_first.uniforms("a", 16).tolist()
    assert (a, b) == (a2, b2)


@pytest.mark.parametrize("seed", [0, 7, SEED_MAX])
def test_a_new_stream_changes_nothing_existing(seed: int) -> None:
    names = ["measure:en_en", "measure:ex_ex", "or:face", "profile"]
    before = {n: Streams(seed).uniforms(n, 4).tolist() for n in names}
    streams = Streams(seed)
    streams.uniforms("a-brand-new-choice", 100)
    streams.generator("another-new-choice").random(10)
    after = {n: streams.uniforms(n, 4).tolist() for n in names}
    assert after == before


@pytest.mark.parametrize("seed", [0, 7, SEED_MAX])
def test_streams_are_independent_of_each_other(seed: int) -> None:
    """Different names give different sequences, and different seeds give different values of one name."""
    s = Streams(seed)
    values = {n: tuple(s.uniforms(n, 8)) for n in ("a", "b", "measure:en_en", "measure:en_ex", "or:face")}
    assert len(set(values.values())) == len(values)
    assert Streams(seed).uniform("a") != Streams(seed ^ 1).uniform("a")


def test_streams_are_uncorrelated() -> None:
    """Two streams read over many seeds are not correlated (|r| small), and each looks uniform."""
    a = np.array([Streams(seed).uniform("a") for seed in range(4000)])
    b = np.array([Streams(seed).uniform("b") for seed in range(4000)])
    assert abs(np.corrcoef(a, b)[0, 1]) < 0.06
    for u in (a, b):
        assert abs(u.mean() - 0.5) < 0.02
        counts = np.histogram(u, bins=10, range=(0, 1))[0]
        assert counts.min() > 300 and counts.max() < 500


@pytest.mark.parametrize("seed", [0, 1, 7, SEED_MAX, "alice"])
def test_uniforms_are_strictly_inside_the_unit_interval(seed: int | str) -> None:
    u = Streams(seed).uniforms("x", 10_000)
    assert u.dtype == np.float64
    assert np.all(u > 0.0) and np.all(u < 1.0)


def test_uniforms_for_keys_matches_named_reads() -> None:
    from app.grammar.seeding import stream_keys

    names = ["measure:en_en", "measure:ex_ex", "or:mouth"]
    s = Streams(99)
    assert s.uniforms_for_keys(stream_keys(names), 3).tolist() == [s.uniform(n, 3) for n in names]


@pytest.mark.parametrize("seed", [0, 7, SEED_MAX, "alice"])
def test_generator_is_reproducible(seed: int | str) -> None:
    first = Streams(seed).generator("g").random(5).tolist()
    assert Streams(seed).generator("g").random(5).tolist() == first
    assert Streams(seed).generator("h").random(5).tolist() != first


def test_generator_pinned() -> None:
    assert Streams(5).generator("g").random(3).tolist() == [
        0.3708090509250278, 0.03509061577733841, 0.3982639479614388]
