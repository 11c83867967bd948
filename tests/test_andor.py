"""The AND-OR graph grammar, exercised on the wall-clock grammar of Lin et al. 2009 and small toys."""

from __future__ import annotations

import json
import math
from collections import Counter
from pathlib import Path
from typing import Any

import pytest

from app.grammar.andor import DerivationError, Grammar, GrammarError, ParseGraph, load_grammar
from app.grammar.seeding import Streams

CLOCK_PATH = Path(__file__).parent / "data" / "clock_grammar.json"

# Branch probabilities with no facts, i.e. with every unconditional or `none`-only branch eligible.
NO_FACT_PROBS = {
    "clock": {"wall_clock": 0.75, "desk_clock": 0.25},
    "frame": {"round_frame": 0.5, "square_frame": 0.3, "diamond_frame": 0.2},
    "hands": {"three_hands": 0.6, "two_hands": 0.4},
    "hour_hand": {"hour_arrow": 0.5, "hour_plain": 0.5},
    "minute_hand": {"minute_arrow": 0.25, "minute_plain": 0.75},
    "second_hand": {"second_needle": 1.0},  # the lollipop needs "playful"
    "numbers": {"arabic_numbers": 0.5 / 0.7, "no_numbers": 0.2 / 0.7},  # roman needs antique/formal
}

# Facts and forced choices that leave nothing to chance.
SETTLED_FACTS = frozenset({"on_desk", "silent", "for_children"})
SETTLED_CHOICES = {"frame": "square_frame", "hour_hand": "hour_arrow", "minute_hand": "minute_plain"}


@pytest.fixture(scope="module")
def clock() -> Grammar:
    return load_grammar(CLOCK_PATH)


def toy() -> dict[str, Any]:
    """A small valid grammar for the validation tests to break."""
    return {
        "name": "toy",
        "root": "top",
        "nodes": {
            "top": {"type": "and", "children": ["pick", "leaf_c"]},
            "pick": {"type": "or", "children": [{"node": "leaf_a", "weight": 2}, {"node": "leaf_b"}]},
            "leaf_a": {"type": "terminal", "value": {"k": 1}},
            "leaf_b": {"type": "terminal"},
            "leaf_c": {"type": "terminal", "value": "c"},
        },
        "relations": [{"name": "near", "kind": "distance", "nodes": ["leaf_a", "leaf_c"]}],
    }


# --- the clock's parse graphs ------------------------------------------------------------


@pytest.mark.parametrize("seed", range(20))
def test_second_hand_is_derived_exactly_when_three_hands_are(clock: Grammar, seed: int) -> None:
    pg = clock.derive(Streams(seed))
    three = pg.chosen("hands") == "three_hands"
    assert pg.contains("second_hand") is three
    assert any(t.value.get("hand") == "second" for t in pg.terminals() if t.value) is three
    active = {r.name for r in pg.active_relations()}
    assert ("shorter(minute_hand, second_hand)" in active) is three
    assert "shorter(hour_hand, minute_hand)" in active


def test_some_seed_yields_three_hands_and_some_two(clock: Grammar) -> None:
    hands = {clock.derive(Streams(seed)).chosen("hands") for seed in range(20)}
    assert hands == {"three_hands", "two_hands"}


@pytest.mark.parametrize("seed", range(10))
def test_shared_hands_are_derived_once_and_do_not_depend_on_the_parent(clock: Grammar, seed: int) -> None:
    three = clock.derive(Streams(seed), choices={"hands": "three_hands"})
    two = clock.derive(Streams(seed), choices={"hands": "two_hands"})
    for pg in (three, two):
        assert pg.nodes.count("hour_hand") == 1
        assert pg.nodes.count("minute_hand") == 1
        assert [c.or_id for c in pg.choices].count("hour_hand") == 1
    assert three.chosen("hour_hand") == two.chosen("hour_hand")
    assert three.chosen("minute_hand") == two.chosen("minute_hand")


def test_a_node_with_two_derived_parents_is_expanded_once() -> None:
    grammar = Grammar.from_dict({
        "root": "top",
        "nodes": {
            "top": {"type": "and", "children": ["left", "right"]},
            "left": {"type": "and", "children": ["shared", "a"]},
            "right": {"type": "and", "children": ["shared", "b"]},
            "shared": {"type": "or", "children": [{"node": "x1"}, {"node": "x2"}]},
            "x1": {"type": "terminal"}, "x2": {"type": "terminal"},
            "a": {"type": "terminal"}, "b": {"type": "terminal"},
        },
    })
    for seed in range(10):
        pg = grammar.derive(Streams(seed))
        assert pg.nodes[:4] == ("top", "left", "shared", pg.chosen("shared"))
        assert pg.nodes.count("shared") == 1
        assert [t.id for t in pg.terminals()] == [pg.chosen("shared"), "a", "b"]
        assert len(pg.choices) == 1


def test_terminals_come_in_traversal_order_with_their_payloads(clock: Grammar) -> None:
    pg = clock.derive(Streams(0), choices={"clock": "desk_clock", "hands": "two_hands"})
    ids = [t.id for t in pg.terminals()]
    assert ids[0].endswith("_frame") and ids[-1] == "stand"
    assert ids[1].startswith("hour_") and ids[2].startswith("minute_")
    assert dict(pg.terminals()[-1].value) == {"part": "stand"}


def test_payloads_handed_out_cannot_be_changed(clock: Grammar) -> None:
    payload = clock.derive(Streams(0)).terminals()[0].value
    with pytest.raises(TypeError):
        payload["shape"] = "triangle"
    assert clock.derive(Streams(0)).terminals()[0].value == payload


@pytest.mark.parametrize("choices", [
    {"frame": "diamond_frame"},
    {"hands": "two_hands", "numbers": "no_numbers"},
    {"clock": "desk_clock", "second_hand": "second_needle"},
])
def test_forced_choices_are_taken(clock: Grammar, choices: dict[str, str]) -> None:
    for seed in range(10):
        pg = clock.derive(Streams(seed), choices=choices)
        for or_id, child in choices.items():
            if pg.contains(or_id):
                assert pg.choice(or_id) == (or_id, child, "forced", 1.0)
        assert pg.contains("stand") is (pg.chosen("clock") == "desk_clock")


@pytest.mark.parametrize(("facts", "choices", "expected"), [
    (set(), {"clock": "banjo"}, ["'banjo'", "not a branch of 'clock'", "wall_clock, desk_clock"]),
    (set(), {"pendulum": "long"}, ["'pendulum' is not a node"]),
    (set(), {"wall_clock": "frame"}, ["'wall_clock' is an AND node, not an OR node"]),
    ({"on_desk"}, {"clock": "wall_clock"}, ["forced choice 'wall_clock'", "OR node 'clock'",
                                            '{"none": ["on_desk"]}', "['on_desk']"]),
])
def test_impossible_forced_choices_say_why(clock: Grammar, facts: set[str], choices: dict[str, str],
                                           expected: list[str]) -> None:
    with pytest.raises(DerivationError) as err:
        clock.derive(Streams(0), facts=frozenset(facts), choices=choices)
    for text in expected:
        assert text in str(err.value)


@pytest.mark.parametrize(("facts", "or_id", "child"), [
    ({"on_desk"}, "clock", "desk_clock"),
    ({"wall_mounted"}, "clock", "wall_clock"),
    ({"silent"}, "hands", "two_hands"),
    ({"for_children"}, "numbers", "arabic_numbers"),
    ({"for_children", "antique"}, "numbers", "arabic_numbers"),
])
def test_context_selects_the_only_eligible_branch(clock: Grammar, facts: set[str], or_id: str,
                                                  child: str) -> None:
    for seed in range(10):
        pg = clock.derive(Streams(seed), facts=frozenset(facts))
        assert pg.choice(or_id) == (or_id, child, "context", 1.0)


def test_a_context_selected_desk_clock_activates_its_relation(clock: Grammar) -> None:
    pg = clock.derive(Streams(0), facts=frozenset({"on_desk"}))
    assert pg.contains("stand")
    assert "below(stand, frame)" in {r.name for r in pg.active_relations()}


@pytest.mark.parametrize("seed", [0, 1, 2, 99, 2**63 - 1, "a string seed"])
def test_settled_derivations_are_the_same_for_every_seed(clock: Grammar, seed: int | str) -> None:
    reference = clock.derive(Streams(12345), facts=SETTLED_FACTS, choices=SETTLED_CHOICES)
    pg = clock.derive(Streams(seed), facts=SETTLED_FACTS, choices=SETTLED_CHOICES)
    assert pg == reference
    assert pg.log_prob == 0.0
    assert {c.how for c in pg.choices} == {"forced", "context"}


@pytest.mark.parametrize(("facts", "or_id", "expected"), [
    (set(), "frame", NO_FACT_PROBS["frame"]),
    (set(), "hands", NO_FACT_PROBS["hands"]),
    (set(), "numbers", NO_FACT_PROBS["numbers"]),
    ({"antique"}, "numbers", {"arabic_numbers": 0.5, "roman_numbers": 0.3, "no_numbers": 0.2}),
    ({"playful"}, "second_hand", {"second_needle": 2 / 3, "second_lollipop": 1 / 3}),
])
def test_choices_over_many_seeds_follow_the_weights(clock: Grammar, facts: set[str], or_id: str,
                                                    expected: dict[str, float]) -> None:
    n = 2000
    force = {"hands": "three_hands"} if or_id == "second_hand" else {}
    counts = Counter(clock.derive(Streams(s), frozenset(facts), force).chosen(or_id) for s in range(n))
    assert set(counts) == set(expected)
    for child, p in expected.items():
        assert counts[child] / n == pytest.approx(p, abs=0.04), child  # about 4 standard errors


@pytest.mark.parametrize(("seed", "choices"), [
    (0, [("clock", "wall_clock", "chance"), ("frame", "round_frame", "chance"),
         ("hands", "three_hands", "chance"), ("hour_hand", "hour_arrow", "chance"),
         ("minute_hand", "minute_arrow", "chance"), ("second_hand", "second_needle", "context"),
         ("numbers", "arabic_numbers", "chance")]),
    (2024, [("clock", "desk_clock", "chance"), ("frame", "round_frame", "chance"),
            ("hands", "two_hands", "chance"), ("hour_hand", "hour_plain", "chance"),
            ("minute_hand", "minute_plain", "chance"), ("numbers", "arabic_numbers", "chance")]),
])
def test_pinned_parse_graphs(clock: Grammar, seed: int, choices: list[tuple[str, str, str]]) -> None:
    pg = clock.derive(Streams(seed))
    assert [(c.or_id, c.child, c.how) for c in pg.choices] == choices


@pytest.mark.parametrize("seed", range(30))
def test_a_chance_choice_reads_the_stream_named_after_its_node(clock: Grammar, seed: int) -> None:
    # The branches tile [0, 1) in declared order: three_hands takes [0, 0.6).
    u = Streams(seed).uniform("or:hands")
    expected = "three_hands" if u < 0.6 else "two_hands"
    assert clock.derive(Streams(seed)).chosen("hands") == expected


def test_an_unreached_or_node_has_no_choice(clock: Grammar) -> None:
    pg = clock.derive(Streams(0), choices={"hands": "two_hands"})
    assert not pg.contains("second_hand")
    assert pg.chosen("second_hand") is None


# --- determinism, serialization, probability ---------------------------------------------


@pytest.mark.parametrize("seed", [0, 7, "neutral"])
def test_derivation_is_deterministic(clock: Grammar, seed: int | str) -> None:
    again = load_grammar(CLOCK_PATH)
    first = clock.derive(Streams(seed), frozenset({"playful"}))
    assert again.derive(Streams(seed), {"playful"}) == first
    assert json.dumps(first.to_dict(), sort_keys=True) == json.dumps(
        clock.derive(Streams(seed), frozenset({"playful"})).to_dict(), sort_keys=True)


@pytest.mark.parametrize("seed", range(5))
def test_parse_graph_json_round_trip(clock: Grammar, seed: int) -> None:
    pg = clock.derive(Streams(seed), frozenset({"antique"}), {"numbers": "roman_numbers"})
    text = json.dumps(pg.to_dict(), sort_keys=True)
    back = ParseGraph.from_dict(json.loads(text))
    assert back == pg
    assert json.dumps(back.to_dict(), sort_keys=True) == text
    assert {"node": "roman_numbers", "value": {"glyphs": "roman", "count": 12}} in json.loads(text)["terminals"]


def test_grammar_json_round_trip(clock: Grammar) -> None:
    again = Grammar.from_dict(json.loads(json.dumps(clock.to_dict())), source="round trip")
    assert again.to_dict() == clock.to_dict()
    for seed in range(20):
        assert again.derive(Streams(seed)) == clock.derive(Streams(seed))


@pytest.mark.parametrize("seed", range(10))
def test_log_prob_sums_the_chance_choices(clock: Grammar, seed: int) -> None:
    pg = clock.derive(Streams(seed))
    expected = sum(math.log(NO_FACT_PROBS[c.or_id][c.child]) for c in pg.choices)
    assert pg.log_prob == pytest.approx(expected, rel=1e-12)
    for c in pg.choices:
        assert c.probability == pytest.approx(NO_FACT_PROBS[c.or_id][c.child], rel=1e-12)


def test_log_prob_of_a_single_chance_choice(clock: Grammar) -> None:
    choices = {k: v for k, v in SETTLED_CHOICES.items() if k != "frame"}
    pg = clock.derive(Streams(0), SETTLED_FACTS, choices)
    assert [c.or_id for c in pg.choices if c.how == "chance"] == ["frame"]
    assert pg.log_prob == pytest.approx(math.log(NO_FACT_PROBS["frame"][pg.chosen("frame")]))


def test_no_eligible_branch_is_a_derivation_error(clock: Grammar) -> None:
    with pytest.raises(DerivationError) as err:
        clock.derive(Streams(0), facts=frozenset({"on_desk", "wall_mounted"}))
    message = str(err.value)
    for text in ["OR node 'clock'", "['on_desk', 'wall_mounted']", "'wall_clock' when", "'desk_clock' when",
                 '{"none": ["wall_mounted"]}']:
        assert text in message


def test_facts_must_not_be_a_bare_string(clock: Grammar) -> None:
    with pytest.raises(TypeError):
        clock.derive(Streams(0), facts="on_desk")


# --- validation --------------------------------------------------------------------------


_DELETE = object()


def _edit(data: dict[str, Any], path: str, value: Any) -> None:
    """Set (or with _DELETE remove) the item at a dotted path such as "nodes.pick.children.0"."""
    *parents, last = path.split(".")
    for key in parents:
        data = data[int(key)] if isinstance(data, list) else data[key]
    if value is _DELETE:
        del data[last]
    else:
        data[int(last) if isinstance(data, list) else last] = value


_WHEN = "nodes.pick.children.0.when"
_WEIGHT = "nodes.pick.children.0.weight"

BROKEN = [
    ("nodes.leaf_c.type", "xor", ["node 'leaf_c'", "unknown node type 'xor'"]),
    ("root", _DELETE, ["no 'root'"]),
    ("root", "nope", ["root 'nope' is not a node"]),
    ("nodes.top.children", ["pick", "leaf_c", "ghost"], ["node 'top'", "child 'ghost' is not a node"]),
    ("relations.0.nodes", ["leaf_a", "ghost"], ["relation 'near'", "node 'ghost' is not a node"]),
    ("nodes.pick.children", [], ["node 'pick'", "non-empty 'children'"]),
    ("nodes.top.children", _DELETE, ["node 'top'", "non-empty 'children'"]),
    ("nodes.leaf_a.children", ["leaf_b"], ["node 'leaf_a'", "terminal node cannot have children"]),
    (_WEIGHT, 0, ["node 'pick' -> 'leaf_a'", "positive finite", "got 0"]),
    (_WEIGHT, -1.5, ["node 'pick' -> 'leaf_a'", "positive finite"]),
    (_WEIGHT, "2", ["node 'pick' -> 'leaf_a'", "positive finite", "'2'"]),
    (_WEIGHT, True, ["node 'pick' -> 'leaf_a'", "positive finite"]),
    (_WEIGHT, float("nan"), ["node 'pick' -> 'leaf_a'", "positive finite"]),
    (_WEIGHT, float("inf"), ["node 'pick' -> 'leaf_a'", "positive finite"]),
    (_WEIGHT, 10**400, ["node 'pick' -> 'leaf_a'", "positive finite"]),
    (_WHEN, {"some": ["AU1"]}, ["node 'pick' -> 'leaf_a'", "unknown key 'some' in 'when'"]),
    (_WHEN, {"any": "AU1"}, ["node 'pick' -> 'leaf_a'", "'when.any' must be a list"]),
    (_WHEN, {"all": ["AU1", 2]}, ["node 'pick' -> 'leaf_a'", "'when.all' must be a list of fact strings"]),
    (_WHEN, "AU1", ["node 'pick' -> 'leaf_a'", "'when' must be an object"]),
    (_WHEN, {"any": []}, ["node 'pick' -> 'leaf_a'", "could never be chosen"]),
    (_WHEN, {"all": ["AU1"], "none": ["AU1"]}, ["node 'pick' -> 'leaf_a'", "can never hold"]),
    ("nodes.pick.children.0.wieght", 2, ["node 'pick' -> 'leaf_a'", "unknown key 'wieght'"]),
    ("nodes.top.children", ["pick", "leaf_c", "pick"], ["node 'top'", "child 'pick' is listed more than once"]),
    ("nodes.pick.children.1", {"node": "leaf_a"}, ["node 'pick'", "child 'leaf_a' is listed more than once"]),
    ("nodes.top.children", ["top", "pick", "leaf_c"], ["vertical cycle: top -> top"]),
    ("nodes.orphan", {"type": "terminal"}, ["node 'orphan'", "not reachable from root 'top'"]),
    ("relations.0.nodes", ["leaf_a"], ["relation 'near'", "2 or more distinct nodes"]),
    ("relations.0.nodes", ["leaf_a", "leaf_a"], ["relation 'near'", "2 or more distinct nodes"]),
    ("relations.0.kind", _DELETE, ["relation 'near'", "'kind'"]),
    ("relations", [toy()["relations"][0]] * 2, ["relation 'near'", "more than once"]),
    ("nodes", {}, ["'nodes' must be a non-empty object"]),
    ("nodes.leaf_b.label", 3, ["node 'leaf_b'", "'label' must be a string"]),
]


@pytest.mark.parametrize(("path", "value", "expected"), BROKEN, ids=[f"{p}={v!r}"[:60] for p, v, _ in BROKEN])
def test_a_broken_grammar_is_refused_with_a_specific_message(path: str, value: Any,
                                                             expected: list[str]) -> None:
    data = toy()
    _edit(data, path, value)
    with pytest.raises(GrammarError) as err:
        Grammar.from_dict(data, source="broken.json")
    message = str(err.value)
    assert message.startswith("broken.json: ")
    for text in expected:
        assert text in message


def test_the_toy_grammar_itself_is_valid() -> None:
    grammar = Grammar.from_dict(toy())
    assert grammar.derive(Streams(0)).contains("leaf_c")


def test_a_vertical_cycle_names_its_nodes() -> None:
    data = toy()
    data["nodes"]["top"]["children"].append("loop_a")
    data["nodes"]["loop_a"] = {"type": "and", "children": ["loop_b"]}
    data["nodes"]["loop_b"] = {"type": "or", "children": [{"node": "leaf_c"}, {"node": "loop_a"}]}
    with pytest.raises(GrammarError, match="vertical cycle: loop_a -> loop_b -> loop_a"):
        Grammar.from_dict(data)


def test_relations_may_form_cycles() -> None:
    data = toy()
    data["relations"] = [
        {"name": "ab", "kind": "distance", "nodes": ["leaf_a", "leaf_b"]},
        {"name": "bc", "kind": "distance", "nodes": ["leaf_b", "leaf_c"]},
        {"name": "ca", "kind": "symmetry", "nodes": ["leaf_c", "leaf_a"], "params": {"axis": "x"}},
    ]
    pg = Grammar.from_dict(data).derive(Streams(0))
    active = [r.name for r in pg.active_relations()]
    assert active == (["ca"] if pg.chosen("pick") == "leaf_a" else ["bc"])


def test_every_problem_is_reported_together() -> None:
    data = toy()
    data["nodes"]["leaf_c"]["type"] = "xor"
    data["nodes"]["pick"]["children"][1]["weight"] = -1
    data["relations"][0]["nodes"] = ["leaf_a", "ghost"]
    data["nodes"]["orphan"] = {"type": "terminal"}
    with pytest.raises(GrammarError) as err:
        Grammar.from_dict(data, source="many.json")
    lines = str(err.value).splitlines()
    assert lines[0] == "many.json: 4 problems in AND-OR grammar:"
    assert len(err.value.problems) == 4 and len(lines) == 5
    assert any("leaf_c" in line and "type" in line for line in lines[1:])
    assert any("leaf_b" in line and "weight" in line for line in lines[1:])
    assert any("ghost" in line for line in lines[1:])
    assert any("orphan" in line and "not reachable" in line for line in lines[1:])


def test_load_grammar_names_the_file(tmp_path: Path) -> None:
    bad = toy()
    bad["root"] = "nope"
    path = tmp_path / "faces.json"
    path.write_text(json.dumps(bad))
    with pytest.raises(GrammarError, match=r"^faces\.json: .*\n  root 'nope'"):
        load_grammar(path)
    path.write_text("{not json")
    with pytest.raises(GrammarError, match=r"(?s)^faces\.json: .*not valid JSON"):
        load_grammar(path)
