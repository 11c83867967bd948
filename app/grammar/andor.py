"""AND-OR graph grammars: seeded derivation of parse graphs.

A grammar is a DAG of AND nodes (every child is derived), OR nodes (one child is derived) and
terminals (leaves with a JSON `value` the grammar does not interpret), plus relations:
horizontal edges that are active in a parse graph when all their nodes were derived. A node
with several parents is derived once and shared.

An OR node takes a forced child if the caller names one, else the one branch whose `when`
holds for the context facts, else draws among the eligible branches by weight with the
uniform of stream "or:<id>". The branches tile [0, 1) in declared order, proportionally to
their weights. Because a stream is named after its node, a choice depends on the seed and the
eligible branches only, never on the path by which its node was reached.
"""

from __future__ import annotations

import json
import math
from bisect import bisect_right
from collections.abc import Iterable, Mapping
from itertools import accumulate
from pathlib import Path
from types import MappingProxyType
from typing import Any

from app.grammar.andor_load import parse_grammar
from app.grammar.andor_model import (
    Branch,
    Choice,
    Condition,
    DerivationError,
    GrammarError,
    Kind,
    Node,
    Relation,
    Terminal,
    freeze,
    or_stream,
    thaw,
)
from app.grammar.seeding import Streams, stream_keys

__all__ = [
    "Branch", "Choice", "Condition", "DerivationError", "Grammar", "GrammarError", "Kind", "Node",
    "ParseGraph", "Relation", "Terminal", "load_grammar", "or_stream",
]

_AND, _OR, _TERMINAL = 0, 1, 2
_KIND_CODE = {Kind.AND: _AND, Kind.OR: _OR, Kind.TERMINAL: _TERMINAL}
_A_KIND = {Kind.AND: "an AND node", Kind.OR: "an OR node", Kind.TERMINAL: "a terminal node"}


class _OrTable:
    """One OR node flattened for the derivation loop, with its Choice records made in advance."""

    __slots__ = (
        "chance",
        "children",
        "conds",
        "context",
        "cum",
        "fixed",
        "forced",
        "logp",
        "node",
        "slot",
        "weights",
    )

    def __init__(self, node: Node, index: Mapping[str, int], slot: int) -> None:
        self.node = node
        self.children = tuple(index[c] for c in node.children)
        weights = [b.weight for b in node.branches]
        if not math.isfinite(sum(weights)):  # huge finite weights: rescale so sums stay finite
            weights = [w / max(weights) for w in weights]
        self.weights = tuple(weights)
        self.conds = tuple(b.when for b in node.branches)
        unconditional = all(c is None for c in self.conds)
        self.fixed = tuple(range(len(self.conds))) if unconditional else None
        self.slot = slot  # position of this node's uniform; -1 if it has a single branch
        self.cum = list(accumulate(self.weights))  # same left-to-right sums as draw()
        probs = [w / self.cum[-1] for w in self.weights]
        self.forced = tuple(Choice(node.id, c, "forced", 1.0) for c in node.children)
        self.context = tuple(Choice(node.id, c, "context", 1.0) for c in node.children)
        self.chance = tuple(Choice(node.id, c, "chance", p) for c, p in zip(node.children, probs))
        self.logp = tuple(math.log(p) for p in probs)

    def eligible(self, facts: frozenset[str]) -> tuple[int, ...] | list[int]:
        if self.fixed is not None:
            return self.fixed
        return [b for b, cond in enumerate(self.conds) if cond is None or cond.holds(facts)]

    def draw(self, eligible: tuple[int, ...] | list[int], u: float) -> tuple[int, Choice, float]:
        """The branch whose share of [0, 1) contains u, its Choice and its log-probability."""
        if len(eligible) == len(self.weights):
            b = min(bisect_right(self.cum, u * self.cum[-1]), len(eligible) - 1)
            return b, self.chance[b], self.logp[b]
        cum = list(accumulate(self.weights[b] for b in eligible))
        b = eligible[min(bisect_right(cum, u * cum[-1]), len(eligible) - 1)]
        p = self.weights[b] / cum[-1]
        return b, Choice(self.node.id, self.node.children[b], "chance", p), math.log(p)

    def refusal(self, facts: frozenset[str], grammar: str) -> DerivationError:
        conds = "; ".join(f"'{c}' when {w}" for c, w in zip(self.node.children, self.conds))
        return DerivationError(
            f"{grammar}: no branch of OR node '{self.node.id}' is eligible for facts {sorted(facts)}: {conds}"
        )


def _always_derived(nodes: list[Node], index: Mapping[str, int], root: int) -> set[int]:
    """Nodes in every parse graph: reached from the root through AND nodes and single-branch ORs."""
    always, todo = {root}, [root]
    while todo:
        node = nodes[todo.pop()]
        if node.kind is Kind.AND or len(node.children) == 1:
            for child in node.children:
                if index[child] not in always:
                    always.add(index[child])
                    todo.append(index[child])
    return always


def _relation_gates(relations: Iterable[Relation], index: Mapping[str, int],
                    always: set[int]) -> tuple[tuple[Relation, int, int, tuple[int, ...]], ...]:
    """Per relation, the nodes whose derivation decides it: two slots, then any more."""
    gates = []
    for relation in relations:
        gate = [index[n] for n in relation.nodes if index[n] not in always]
        gate += [-1] * (2 - len(gate))  # -1: derive() keeps that slot of `seen` set
        gates.append((relation, gate[0], gate[1], tuple(gate[2:])))
    return tuple(gates)


class ParseGraph:
    """One derivation: the nodes reached, each reached OR node's choice, terminals, active relations."""

    __slots__ = (
        "_by_or",
        "_node_set",
        "_relations",
        "_terminals",
        "choices",
        "facts",
        "grammar",
        "log_prob",
        "nodes",
        "root",
    )

    def __init__(self, grammar: str, root: str, facts: frozenset[str], nodes: tuple[str, ...],
                 choices: tuple[Choice, ...], terminals: tuple[Terminal, ...],
                 relations: tuple[Relation, ...], log_prob: float) -> None:
        self.grammar, self.root, self.facts, self.nodes = grammar, root, facts, nodes
        self.choices, self.log_prob = choices, log_prob  # log-probability of the chance choices
        self._terminals, self._relations = terminals, relations
        self._by_or: dict[str, Choice] | None = None  # built on first use: most callers ask little
        self._node_set: frozenset[str] | None = None

    def choice(self, or_id: str) -> Choice | None:
        if self._by_or is None:
            self._by_or = {c.or_id: c for c in self.choices}
        return self._by_or.get(or_id)

    def chosen(self, or_id: str) -> str | None:
        """The child chosen at `or_id`, or None if that OR node was not reached."""
        choice = self.choice(or_id)
        return None if choice is None else choice.child

    def terminals(self) -> tuple[Terminal, ...]:
        """The terminals reached, in traversal order (depth first, children in declared order)."""
        return self._terminals

    def contains(self, node_id: str) -> bool:
        if self._node_set is None:
            self._node_set = frozenset(self.nodes)
        return node_id in self._node_set

    def active_relations(self) -> tuple[Relation, ...]:
        """The relations all of whose nodes were derived, in the grammar's order."""
        return self._relations

    def to_dict(self) -> dict[str, Any]:
        return {
            "grammar": self.grammar,
            "root": self.root,
            "facts": sorted(self.facts),
            "nodes": list(self.nodes),
            "choices": [{"or": c.or_id, "child": c.child, "how": c.how, "probability": c.probability}
                        for c in self.choices],
            "terminals": [{"node": t.id, "value": thaw(t.value)} for t in self._terminals],
            "relations": [r.to_dict() for r in self._relations],
            "log_prob": self.log_prob,
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> ParseGraph:
        return cls(
            data["grammar"], data["root"], frozenset(data["facts"]), tuple(data["nodes"]),
            tuple(Choice(c["or"], c["child"], c["how"], float(c["probability"])) for c in data["choices"]),
            tuple(Terminal(t["node"], freeze(t["value"])) for t in data["terminals"]),
            tuple(Relation(r["name"], r["kind"], tuple(r["nodes"]), freeze(r.get("params", {})))
                  for r in data["relations"]),
            float(data["log_prob"]),
        )

    def _key(self) -> tuple[Any, ...]:
        return (self.grammar, self.root, self.facts, self.nodes, self.choices, self._terminals,
                self._relations, self.log_prob)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, ParseGraph) and self._key() == other._key()

    __hash__ = None  # type: ignore[assignment]

    def __repr__(self) -> str:
        picks = ", ".join(f"{c.or_id}={c.child}" for c in self.choices)
        return f"ParseGraph({self.grammar}: {picks}; log_prob={self.log_prob:.4f})"


class Grammar:
    """A validated AND-OR grammar compiled for derivation; build it with from_dict or load_grammar."""

    def __init__(self, name: str, root: str, nodes: Mapping[str, Node], relations: Iterable[Relation],
                 source: str = "<grammar>") -> None:
        self.name, self.root, self.source = name, root, source
        self.nodes: Mapping[str, Node] = MappingProxyType(dict(nodes))
        self.relations = tuple(relations)
        self._compile()

    @classmethod
    def from_dict(cls, data: Any, source: str = "<dict>") -> Grammar:
        name, root, nodes, relations = parse_grammar(data, source)
        return cls(name, root, nodes, relations, source)

    def to_dict(self) -> dict[str, Any]:
        return {
            "name": self.name,
            "root": self.root,
            "nodes": {nid: node.to_dict() for nid, node in self.nodes.items()},
            "relations": [r.to_dict() for r in self.relations],
        }

    def _compile(self) -> None:
        nodes = list(self.nodes.values())
        index = {n.id: i for i, n in enumerate(nodes)}
        random_ors = [n.id for n in nodes if n.kind is Kind.OR and len(n.children) > 1]
        slot = {nid: k for k, nid in enumerate(random_ors)}
        self._ids = tuple(index)
        self._index = index
        self._root_index = index[self.root]
        self._kinds = tuple(_KIND_CODE[n.kind] for n in nodes)
        # Reversed so that popping the stack visits children in declared order.
        self._push = tuple(tuple(index[c] for c in reversed(n.children)) for n in nodes)
        self._tables = tuple(_OrTable(n, index, slot.get(n.id, -1)) if n.kind is Kind.OR else None
                             for n in nodes)
        self._terminals = tuple(Terminal(n.id, n.value) if n.kind is Kind.TERMINAL else None for n in nodes)
        self._keys = stream_keys([or_stream(nid) for nid in random_ors])
        self._gates = _relation_gates(self.relations, index, _always_derived(nodes, index, self._root_index))

    def derive(self, streams: Streams, facts: Iterable[str] = frozenset(),
               choices: Mapping[str, str] | None = None) -> ParseGraph:
        """Derive a parse graph from the root.

        `choices` forces OR nodes (OR id -> child id); a forced OR node that the derivation does
        not reach is ignored. `streams` supplies one uniform per OR node, from stream "or:<id>".
        """
        if isinstance(facts, str):
            raise TypeError("facts must be a collection of strings, not a single string")
        facts = facts if isinstance(facts, frozenset) else frozenset(facts)
        forced = self._forced(choices) if choices else {}
        kinds, push, tables, terminals = self._kinds, self._push, self._tables, self._terminals
        seen = bytearray(len(kinds) + 1)
        seen[-1] = 1  # the slot that relation gates point at for nodes derived in every parse graph
        order: list[int] = []
        made: list[Choice] = []
        reached: list[Terminal] = []
        log_prob = 0.0
        uniforms: list[float] | None = None
        stack = [self._root_index]
        while stack:
            i = stack.pop()
            if seen[i]:
                continue
            seen[i] = 1
            order.append(i)
            kind = kinds[i]
            if kind == _AND:
                stack.extend(push[i])
            elif kind == _TERMINAL:
                reached.append(terminals[i])
            else:
                table = tables[i]
                b = forced.get(i, -1)
                if b >= 0:
                    choice = self._check_forced(table, b, facts)
                else:
                    eligible = table.eligible(facts)
                    if len(eligible) == 1:
                        b = eligible[0]
                        choice = table.context[b]
                    elif not eligible:
                        raise table.refusal(facts, self.name)
                    else:
                        if uniforms is None:  # one vectorized call serves every OR node
                            uniforms = streams.uniforms_for_keys(self._keys).tolist()
                        b, choice, logp = table.draw(eligible, uniforms[table.slot])
                        log_prob += logp
                made.append(choice)
                stack.append(table.children[b])
        active = [r for r, a, b, rest in self._gates
                  if seen[a] and seen[b] and (not rest or all(map(seen.__getitem__, rest)))]
        nodes = tuple(map(self._ids.__getitem__, order))
        return ParseGraph(self.name, self.root, facts, nodes, tuple(made), tuple(reached), tuple(active), log_prob)

    def _check_forced(self, table: _OrTable, b: int, facts: frozenset[str]) -> Choice:
        cond = table.conds[b]
        if cond is not None and not cond.holds(facts):
            raise DerivationError(
                f"{self.name}: forced choice '{table.node.children[b]}' of OR node '{table.node.id}' is not "
                f"eligible: its condition {cond} does not hold for facts {sorted(facts)}"
            )
        return table.forced[b]

    def _forced(self, choices: Mapping[str, str]) -> dict[int, int]:
        forced: dict[int, int] = {}
        problems = []
        for or_id, child in choices.items():
            node = self.nodes.get(or_id)
            if node is None or node.kind is not Kind.OR:
                what = "not a node" if node is None else _A_KIND[node.kind]
                problems.append(f"cannot force '{or_id}' -> '{child}': '{or_id}' is {what}, not an OR node")
            elif child not in node.children:
                problems.append(f"cannot force '{or_id}' -> '{child}': not a branch of '{or_id}' "
                                f"(branches: {', '.join(node.children)})")
            else:
                forced[self._index[or_id]] = node.children.index(child)
        if problems:
            raise DerivationError(f"{self.name}: " + "; ".join(problems))
        return forced


def load_grammar(path: str | Path) -> Grammar:
    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise GrammarError(path.name, [f"not valid JSON: {exc}"]) from exc
    return Grammar.from_dict(data, source=path.name)
