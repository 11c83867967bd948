"""Reading an AND-OR grammar from its JSON form, reporting every problem at once.

Each problem is one line naming the node or relation at fault. Nodes, branches and relations
reject unknown keys, because a misspelt "weight" or "when" would otherwise be silently
ignored and change the grammar's meaning.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from app.grammar.andor_model import Branch, Condition, GrammarError, Kind, Node, Relation, freeze

_TOP_KEYS = frozenset({"name", "description", "root", "nodes", "relations"})
_NODE_KEYS = {
    Kind.AND: frozenset({"type", "label", "attrs", "children"}),
    Kind.OR: frozenset({"type", "label", "attrs", "children"}),
    Kind.TERMINAL: frozenset({"type", "label", "attrs", "value"}),
}
_BRANCH_KEYS = frozenset({"node", "weight", "when"})
_WHEN_KEYS = ("all", "any", "none")
_RELATION_KEYS = frozenset({"name", "kind", "nodes", "params"})


def _is_text(value: Any) -> bool:
    return isinstance(value, str) and bool(value)


def _parse_weight(raw: Any, where: str, problems: list[str]) -> float:
    try:
        weight = float(raw) if isinstance(raw, (int, float)) and not isinstance(raw, bool) else math.nan
    except OverflowError:
        weight = math.inf
    if not (math.isfinite(weight) and weight > 0):
        problems.append(f"{where}: weight must be a positive finite number, got {raw!r}")
        return 1.0
    return weight


def _parse_when(raw: Any, where: str, problems: list[str]) -> Condition | None:
    if not isinstance(raw, dict):
        problems.append(f"{where}: 'when' must be an object with keys all/any/none, got {raw!r}")
        return None
    sets: dict[str, frozenset[str]] = {}
    for key, facts in raw.items():
        if key not in _WHEN_KEYS:
            problems.append(f"{where}: unknown key {key!r} in 'when' (expected all, any, none)")
        elif not isinstance(facts, list) or not all(_is_text(f) for f in facts):
            problems.append(f"{where}: 'when.{key}' must be a list of fact strings, got {facts!r}")
        else:
            sets[key] = frozenset(facts)
    cond = Condition(sets.get("all", frozenset()), sets.get("any", frozenset()), sets.get("none", frozenset()))
    if "any" in sets and not cond.any_of:
        problems.append(f"{where}: 'when.any' is empty, so the branch could never be chosen")
    if cond.all_of & cond.none_of or (cond.any_of and cond.any_of <= cond.none_of):
        problems.append(f"{where}: 'when' {cond} can never hold")
    return cond


def _parse_branch(raw: Any, where: str, problems: list[str]) -> Branch | None:
    if not isinstance(raw, dict) or not _is_text(raw.get("node")):
        problems.append(f"{where}: an OR child must be an object with a 'node' id, got {raw!r}")
        return None
    where = f"{where} -> '{raw['node']}'"
    for key in sorted(set(raw) - _BRANCH_KEYS):
        problems.append(f"{where}: unknown key {key!r}")
    weight = _parse_weight(raw.get("weight", 1.0), where, problems)
    when = _parse_when(raw["when"], where, problems) if "when" in raw else None
    return Branch(raw["node"], weight, when)


def _parse_children(node: Node, raw: Any, problems: list[str]) -> Node:
    where = f"node '{node.id}'"
    if not isinstance(raw, list) or not raw:
        problems.append(f"{where}: an {node.kind.value.upper()} node needs a non-empty 'children' list")
        return node
    if node.kind is Kind.AND:
        children = tuple(c for c in raw if _is_text(c))
        if len(children) < len(raw):
            problems.append(f"{where}: AND children must be node ids, got {raw!r}")
        branches: tuple[Branch, ...] = ()
    else:
        parsed = [_parse_branch(b, where, problems) for b in raw]
        branches = tuple(b for b in parsed if b is not None)
        children = tuple(b.node for b in branches)
    for child in sorted({c for c in children if children.count(c) > 1}):
        problems.append(f"{where}: child '{child}' is listed more than once")
    return Node(node.id, node.kind, children, branches, None, node.label, node.attrs)


def _parse_node(nid: str, raw: Any, problems: list[str]) -> Node | None:
    where = f"node '{nid}'"
    if not isinstance(raw, dict):
        problems.append(f"{where}: must be an object, got {raw!r}")
        return None
    try:
        kind = Kind(raw.get("type"))
    except ValueError:
        problems.append(f"{where}: unknown node type {raw.get('type')!r} (expected and, or, terminal)")
        return None
    if kind is Kind.TERMINAL and "children" in raw:
        problems.append(f"{where}: a terminal node cannot have children")
    for key in sorted(set(raw) - _NODE_KEYS[kind] - {"children"}):
        problems.append(f"{where}: unknown key {key!r}")
    label = raw.get("label")
    if label is not None and not isinstance(label, str):
        problems.append(f"{where}: 'label' must be a string, got {label!r}")
    attrs = raw.get("attrs", {})
    if not isinstance(attrs, dict):
        problems.append(f"{where}: 'attrs' must be an object, got {attrs!r}")
        attrs = {}
    node = Node(nid, kind, value=freeze(raw.get("value")), label=label, attrs=freeze(attrs))
    return node if kind is Kind.TERMINAL else _parse_children(node, raw.get("children"), problems)


def _parse_relation(raw: Any, where: str, known: Mapping[str, Any], problems: list[str]) -> Relation | None:
    if not isinstance(raw, dict) or not _is_text(raw.get("name")):
        problems.append(f"{where}: a relation must be an object with a non-empty 'name', got {raw!r}")
        return None
    where = f"relation '{raw['name']}'"
    for key in sorted(set(raw) - _RELATION_KEYS):
        problems.append(f"{where}: unknown key {key!r}")
    kind, nodes, params = raw.get("kind"), raw.get("nodes"), raw.get("params", {})
    if not _is_text(kind):
        problems.append(f"{where}: 'kind' must be a non-empty string, got {kind!r}")
    if not isinstance(params, dict):
        problems.append(f"{where}: 'params' must be an object, got {params!r}")
        params = {}
    if not isinstance(nodes, list) or not all(_is_text(n) for n in nodes):
        problems.append(f"{where}: 'nodes' must be a list of node ids, got {nodes!r}")
        return None
    if len(set(nodes)) < 2 or len(set(nodes)) < len(nodes):
        problems.append(f"{where}: a relation needs 2 or more distinct nodes, got {nodes!r}")
    for nid in nodes:
        if nid not in known:
            problems.append(f"{where}: node '{nid}' is not a node of the grammar")
    return Relation(raw["name"], str(kind), tuple(nodes), freeze(params))


def _parse_relations(raw: Any, known: Mapping[str, Any], problems: list[str]) -> list[Relation]:
    if not isinstance(raw, list):
        problems.append(f"'relations' must be a list, got {raw!r}")
        return []
    parsed = [_parse_relation(r, f"relation #{k}", known, problems) for k, r in enumerate(raw)]
    relations = [r for r in parsed if r is not None]
    names = [r.name for r in relations]
    for name in sorted({n for n in names if names.count(n) > 1}):
        problems.append(f"relation '{name}': the name is used more than once")
    return relations


def _find_cycles(edges: Mapping[str, tuple[str, ...]]) -> list[list[str]]:
    """Each distinct vertical cycle found by depth-first search, as a closed path of ids."""
    state: dict[str, int] = {}  # 1: on the current path, 2: finished
    cycles: dict[frozenset[str], list[str]] = {}
    for start in edges:
        if start in state:
            continue
        path, pending = [start], [iter(edges[start])]
        state[start] = 1
        while pending:
            child = next(pending[-1], None)
            if child is None:
                state[path.pop()] = 2
                pending.pop()
            elif state.get(child) == 1:
                cycle = path[path.index(child):] + [child]
                cycles.setdefault(frozenset(cycle), cycle)
            elif child not in state:
                state[child] = 1
                path.append(child)
                pending.append(iter(edges[child]))
    return list(cycles.values())


def _reachable(root: str, edges: Mapping[str, tuple[str, ...]]) -> set[str]:
    seen, todo = {root}, [root]
    while todo:
        for child in edges[todo.pop()]:
            if child not in seen:
                seen.add(child)
                todo.append(child)
    return seen


def _raw_children(raw: Any) -> list[str]:
    """Child ids of a node as written, so that a malformed node still shows what it reaches."""
    children = raw.get("children") if isinstance(raw, dict) else None
    if not isinstance(children, list):
        return []
    ids = [c.get("node") if isinstance(c, dict) else c for c in children]
    return [c for c in ids if _is_text(c)]


def _check_graph(root: Any, nodes: Mapping[str, Node], raw_nodes: Mapping[str, Any], problems: list[str]) -> None:
    written = {nid: _raw_children(raw) for nid, raw in raw_nodes.items()}
    for node in nodes.values():
        for child in node.children:
            if child not in raw_nodes:
                problems.append(f"node '{node.id}': child '{child}' is not a node of the grammar")
    edges = {nid: tuple(c for c in children if c in raw_nodes) for nid, children in written.items()}
    for cycle in _find_cycles(edges):
        problems.append(f"vertical cycle: {' -> '.join(cycle)}")
    if root is None:
        problems.append("no 'root' given")
    elif not isinstance(root, str) or root not in raw_nodes:
        problems.append(f"root {root!r} is not a node of the grammar")
    else:
        reached = _reachable(root, edges)
        for nid in raw_nodes:
            if nid not in reached:
                problems.append(f"node '{nid}': not reachable from root '{root}'")


def parse_grammar(data: Any, source: str) -> tuple[str, str, dict[str, Node], list[Relation]]:
    """The name, root, nodes and relations of a grammar's JSON form, or GrammarError listing every problem."""
    if not isinstance(data, dict):
        raise GrammarError(source, [f"a grammar must be a JSON object, got {type(data).__name__}"])
    problems = [f"unknown top-level key {key!r}" for key in sorted(set(data) - _TOP_KEYS)]
    name = data.get("name", source)
    if not _is_text(name):
        problems.append(f"'name' must be a non-empty string, got {name!r}")
    raw_nodes = data.get("nodes")
    if not isinstance(raw_nodes, dict) or not raw_nodes:
        problems.append("'nodes' must be a non-empty object mapping node ids to nodes")
        raw_nodes = {}
    parsed = {nid: _parse_node(nid, raw, problems) for nid, raw in raw_nodes.items()}
    nodes = {nid: node for nid, node in parsed.items() if node is not None}
    relations = _parse_relations(data.get("relations", []), raw_nodes, problems)
    _check_graph(data.get("root"), nodes, raw_nodes, problems)
    if problems:
        raise GrammarError(source, problems)
    return name, data["root"], nodes, relations
