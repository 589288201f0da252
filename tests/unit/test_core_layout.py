"""The core has no import cycle (issue 17): no module of `crates/mps-core/src` reaches itself through
the `use` paths of its code (comments and unit tests aside). A child module may use its parent, as
the step's phases use `simulation::Simulation`; the parent then only declares it."""

from __future__ import annotations

import re
from pathlib import Path

SRC = Path(__file__).resolve().parents[2] / "crates" / "mps-core" / "src"


def module_name(path: Path) -> str:
    """`simulation::step` for simulation/step.rs, `pressure` for pressure/mod.rs, '' for lib.rs."""
    parts = list(path.relative_to(SRC).with_suffix("").parts)
    if parts[-1] in ("mod", "lib"):
        parts = parts[:-1]
    return "::".join(parts)


def code(path: Path) -> str:
    """The file's code without its unit tests and comments."""
    return re.sub(r"//.*", "", path.read_text(encoding="utf-8").split("#[cfg(test)]")[0])


def dependencies() -> dict[str, set[str]]:
    """Each module and the modules its code names: crate:: paths, super:: paths, and a mod.rs's
    `use child::` lines."""
    files = {module_name(p): p for p in SRC.rglob("*.rs")}

    def resolve(path: str) -> str | None:
        parts = path.split("::")
        for n in range(len(parts), 0, -1):
            if "::".join(parts[:n]) in files:
                return "::".join(parts[:n])
        return None

    graph = {}
    for name, path in files.items():
        text = code(path)
        parent = name.rsplit("::", 1)[0] if "::" in name else ""
        named = set(re.findall(r"crate::([a-z_]+(?:::[a-z_]+)*)", text))
        named |= {f"{parent}::{m}".strip(":") for m in re.findall(r"super::([a-z_]+(?:::[a-z_]+)*)", text)}
        if path.name == "mod.rs":
            named |= {f"{name}::{m}" for m in re.findall(r"^\s*(?:pub )?use ([a-z_]+)::", text, re.MULTILINE)}
        graph[name] = {resolve(n) for n in named} - {None, name}
        if re.search(r"super::[A-Z]", text):
            graph[name].add(parent)
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while (w := stack.pop()) != v:
                component.append(w)
            if component:
                found.append(sorted([v, *component]))

    for v in graph:
        if v not in index:
            visit(v)
    return found


def test_the_core_has_no_import_cycle():
    graph = dependencies()
    assert {"simulation", "simulation::step", "pressure::linalg::cg", "models::xsph"} <= set(graph)
    assert "simulation" in graph["simulation::step"]  # the child uses its parent, which it must
    assert not cycles(graph), cycles(graph)


def test_a_cycle_is_found():
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
