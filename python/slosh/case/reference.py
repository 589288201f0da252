"""The case file's reference in Markdown, from its JSON Schema (`slosh schema --markdown`, and the
documentation site's case-file page, which renders it at build time): one table per object of the
file, from the top level down, each key with its type, default, range and description.

Headings carry their anchors as `{#id}` (Python-Markdown's attr_list), which the type column links to.
"""

from __future__ import annotations

import json
import re
from typing import Any

BOUNDS = (("exclusiveMinimum", ">"), ("minimum", ">="), ("exclusiveMaximum", "<"), ("maximum", "<="))
"""JSON Schema's numeric bounds and how the range column writes each."""


def reference_markdown(schema: dict[str, Any]) -> str:
    """The reference of the object `schema` describes (a pydantic model's `model_json_schema()`), its
    `$defs` included: a section per object, each after the section of the object it is first met in."""
    definitions = schema.get("$defs", {})
    places: dict[str, str] = {}  # each object's `$defs` name: the path of its section, where it is first met
    out: list[str] = []

    def visit(path: str, node: dict[str, Any]) -> None:
        met = len(places)
        required = set(node.get("required", ()))
        rows = []
        for key, prop in _tag_first(node.get("properties", {})):
            kind = _kind(prop, f"{path}.{key}" if path else key, places)
            default = "required" if key in required else _default(prop)
            cells = [f"`{key}`", kind, default, _range(prop), _text(prop.get("description", ""))]
            rows.append("| " + " | ".join(cells) + " |")
        out.append(_section(path, node.get("description"), rows))
        for name in list(places)[met:]:
            visit(places[name], definitions[name])

    visit("", schema)
    return "\n".join(out)


def _section(path: str, description: str | None, rows: list[str]) -> str:
    title = f"`{path}`" if path else "The top level"
    lines = [f"## {title} {{#{anchor(path)}}}", ""]
    if description:
        lines += [description, ""]
    lines += ["| key | type | default | range | description |", "| --- | --- | --- | --- | --- |", *rows]
    return "\n".join([*lines, ""])


def _tag_first(properties: dict[str, Any]) -> list[tuple[str, Any]]:
    """The keys in the model's order, except that the tag of a member of a union (`dof: sway`, a
    constant) comes first, before the keys its base class gives."""
    return sorted(properties.items(), key=lambda item: "const" not in item[1])


def anchor(path: str) -> str:
    """The heading id of the section of `path` (`motion[] (dof: sway)` -> `motion-dof-sway`)."""
    return re.sub(r"[^a-z0-9]+", "-", path.lower()).strip("-") or "top-level"


def _kind(prop: dict[str, Any], path: str, places: dict[str, str]) -> str:
    """The type of `prop`, at `path`, as the table writes it; an object links to its section, which
    `places` gets where it has none yet."""

    def link(text: str, ref: str, at: str) -> str:
        return f"[{text}](#{anchor(places.setdefault(ref.rsplit('/', 1)[-1], at))})"

    if "$ref" in prop:
        return link("object", prop["$ref"], path)
    if "anyOf" in prop:
        members = [_kind(p, path, places) for p in prop["anyOf"] if p.get("type") != "null"]
        return " or ".join(members + ["null"] * (len(members) < len(prop["anyOf"])))
    if "discriminator" in prop:
        tag, mapping = prop["discriminator"]["propertyName"], prop["discriminator"]["mapping"]
        order = [member["$ref"] for member in prop["oneOf"]]  # the union's order; the mapping is sorted
        values = sorted(mapping, key=lambda value: order.index(mapping[value]))
        links = [link(value, mapping[value], f"{path} ({tag}: {value})") for value in values]
        return f"object by `{tag}`: " + ", ".join(links)
    if "enum" in prop:
        return " or ".join(_value(v) for v in prop["enum"])
    if "const" in prop:
        return _value(prop["const"])
    if prop.get("type") == "array" and "prefixItems" in prop:
        return "[" + ", ".join(_kind(p, path, places) for p in prop["prefixItems"]) + "]"
    if prop.get("type") == "array":
        return "list of " + _kind(prop["items"], f"{path}[]", places)
    if prop.get("type") == "object" and isinstance(prop.get("additionalProperties"), dict):
        return "map of names to " + _kind(prop["additionalProperties"], f"{path}.<name>", places)
    return prop.get("type", "any")


def _default(prop: dict[str, Any]) -> str:
    if "default" not in prop:
        return ""
    value = prop["default"]
    if isinstance(value, dict) and value:
        return "its keys' defaults"
    return _value(value)


def _range(prop: dict[str, Any]) -> str:
    """The bounds on `prop`'s number, or on the number a nullable or a map's value holds."""
    bounds = [f"{sign} {prop[key]:g}" for key, sign in BOUNDS if key in prop]
    if bounds:
        return ", ".join(bounds)
    inner = [p for p in prop.get("anyOf", []) if p.get("type") != "null"]
    if isinstance(prop.get("additionalProperties"), dict):
        inner.append(prop["additionalProperties"])
    return next((r for r in map(_range, inner) if r), "")


def _value(value: Any) -> str:
    """A value as a case file writes it: strings bare, everything else as JSON (which YAML reads too)."""
    text = value if isinstance(value, str) else json.dumps(value)
    return f"`{text}`"


def _text(description: str) -> str:
    """A description as one table cell: on one line, its bars escaped, and a `<` that would open an
    HTML tag (`runs/<name>`)."""
    return re.sub(r"<(?=[A-Za-z/!?])", "&lt;", " ".join(description.split()).replace("|", "\\|"))
