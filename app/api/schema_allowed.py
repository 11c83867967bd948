"""What a body field allows, said from the model's JSON schema, for a problem's `allowed`.

pydantic names only the bound a value broke ("greater than or equal to 1"); a client fixing
the value needs the whole range. The field is found in the schema by the error's location
(the tags pydantic adds for a union's members, such as `int` or `list[...]`, are skipped) and
its constraints are said in the words the other problems use: "an integer 1..50", "one of:
png, svg", "text of at most 64 characters matching ^[a-z]+$".
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

_TYPES = {"integer": "an integer", "number": "a number", "string": "text", "boolean": "true or false",
          "array": "a list", "object": "an object", "null": "null"}


def allowed_at(schema: dict[str, Any], loc: Sequence[Any]) -> str | None:
    """The constraints of the field at `loc` in `schema`, in words; None when it has none to say."""
    node: dict[str, Any] = schema
    for k, part in enumerate(loc):
        child = _child(schema, node, part)
        if child is not None:
            node = child
        elif not is_tag(part):
            fields = [f for b in _branches(schema, node) for f in b.get("properties", {})]
            return "the fields " + ", ".join(fields) if fields and k == len(loc) - 1 else None
    return None if node is schema else _describe(schema, node)


def is_tag(part: Any) -> bool:
    """A union member's tag in an error's location (`int`, `list[int]`, `function-after[...]`):
    no field of the request models is named so."""
    return isinstance(part, str) and ("[" in part or "-" in part or part in _TAGS)


_TAGS = frozenset({"int", "str", "float", "bool", "none", "dict", "list", "bytes", "literal"})


def _resolve(root: dict[str, Any], node: dict[str, Any]) -> dict[str, Any]:
    while "$ref" in node:
        node = root.get("$defs", {}).get(node["$ref"].rsplit("/", 1)[-1], {})
    return node


def _branches(root: dict[str, Any], node: dict[str, Any]) -> list[dict[str, Any]]:
    node = _resolve(root, node)
    options = node.get("anyOf") or node.get("oneOf")
    return [_resolve(root, b) for b in options] if options else [node]


def _child(root: dict[str, Any], node: dict[str, Any], part: Any) -> dict[str, Any] | None:
    for branch in _branches(root, node):
        if isinstance(part, str) and part in branch.get("properties", {}):
            return branch["properties"][part]
        if isinstance(part, int) and isinstance(branch.get("items"), dict):
            return branch["items"]
        if isinstance(part, str) and isinstance(branch.get("additionalProperties"), dict):
            return branch["additionalProperties"]
    return None


def _describe(root: dict[str, Any], node: dict[str, Any]) -> str | None:
    said = [s for s in (_one(b) for b in _branches(root, node)) if s]
    return " or ".join(dict.fromkeys(said)) or None


def _bound(value: float) -> str:
    """A bound as a person writes it: 86400000, not 8.64e+07; 0.5 as it is."""
    return str(int(value)) if float(value).is_integer() else f"{value:g}"


def _one(node: dict[str, Any]) -> str | None:
    if "enum" in node:
        return "one of: " + ", ".join(map(str, node["enum"]))
    if "const" in node:
        return str(node["const"]).lower() if isinstance(node["const"], bool) else str(node["const"])
    kind = node.get("type")
    if kind in ("integer", "number"):
        low = node.get("minimum", node.get("exclusiveMinimum"))
        high = node.get("maximum", node.get("exclusiveMaximum"))
        exclusive = "exclusiveMinimum" in node or "exclusiveMaximum" in node
        if low is not None and high is not None and not exclusive:
            return f"{_TYPES[kind]} {_bound(low)}..{_bound(high)}"
        bounds = [f"{'>' if 'exclusiveMinimum' in node else '>='} {_bound(low)}" if low is not None else "",
                  f"{'<' if 'exclusiveMaximum' in node else '<='} {_bound(high)}" if high is not None else ""]
        if any(bounds):
            return f"{_TYPES[kind]} " + " and ".join(b for b in bounds if b)
    if kind == "string":
        low, high, pattern = node.get("minLength"), node.get("maxLength"), node.get("pattern")
        size = (f" of {low}..{high} characters" if low is not None and high is not None else
                f" of at least {low} characters" if low is not None else
                f" of at most {high} characters" if high is not None else "")
        return f"text{size}" + (f" matching {pattern}" if pattern else "")
    if kind == "array" and ("minItems" in node or "maxItems" in node):
        low, high = node.get("minItems"), node.get("maxItems")
        return (f"a list of {low}..{high} items" if low is not None and high is not None else
                f"a list of at least {low} items" if low is not None else f"a list of at most {high} items")
    return _TYPES.get(kind) if isinstance(kind, str) else None
