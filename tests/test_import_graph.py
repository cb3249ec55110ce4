"""The import graph of flapopt (with its problem kinds, flapopt.problems) has no cycle, and
no problem kind imports another (docs/architecture.md). Every import counts, at module
level or inside a function (a lazy import hides a cycle, it does not break it), and so
does `importlib.import_module` of a literal name; imports under `if TYPE_CHECKING:` do
not. A package's `__init__` is an edge only where an import names the package itself.
The kinds themselves are imported by name (`flapopt.problems.registry`), not by a
literal import, so the registry is no edge to them."""

from __future__ import annotations

import ast
from pathlib import Path

from flapopt.problems import KINDS

ROOT = Path(__file__).resolve().parent.parent
SOURCES = {"flapopt": ROOT / "flapopt", "flapopt.problems": ROOT / "problems"}


def module_files() -> dict[str, Path]:
    """Every module of flapopt and of flapopt.problems by its dotted name."""
    modules: dict[str, Path] = {}
    for package, folder in SOURCES.items():
        for path in sorted(folder.rglob("*.py")):
            parts = path.relative_to(folder).with_suffix("").parts
            if parts[-1] == "__init__":
                parts = parts[:-1]
            modules[".".join((package, *parts))] = path
    return modules


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


class _Imports(ast.NodeVisitor):
    """The names a module imports, anywhere in it, outside `if TYPE_CHECKING:` blocks."""

    def __init__(self, name: str, is_package: bool, modules: set[str]):
        self.package = name if is_package else name.rpartition(".")[0]
        self.modules = modules
        self.found: set[str] = set()

    def _add(self, name: str) -> None:
        if name in self.modules:
            self.found.add(name)

    def visit_If(self, node: ast.If) -> None:
        if _is_type_checking(node.test):
            for statement in node.orelse:
                self.visit(statement)
            return
        self.generic_visit(node)

    def visit_Import(self, node: ast.Import) -> None:
        for alias in node.names:
            self._add(alias.name)

    def visit_ImportFrom(self, node: ast.ImportFrom) -> None:
        if node.level:
            base = self.package.split(".")
            base = base[:len(base) - (node.level - 1)]
            source = ".".join([*base, *([node.module] if node.module else [])])
        else:
            source = node.module or ""
        for alias in node.names:
            submodule = f"{source}.{alias.name}"
            self._add(submodule if submodule in self.modules else source)

    def visit_Call(self, node: ast.Call) -> None:
        function = node.func
        name = function.attr if isinstance(function, ast.Attribute) else (
            function.id if isinstance(function, ast.Name) else None)
        if (name == "import_module" and node.args and isinstance(node.args[0], ast.Constant)
                and isinstance(node.args[0].value, str)):
            self._add(node.args[0].value)
        self.generic_visit(node)


def import_graph() -> dict[str, set[str]]:
    """Each module's imports of other modules of flapopt."""
    files = module_files()
    names = set(files)
    graph = {}
    for name, path in files.items():
        visitor = _Imports(name, path.name == "__init__.py", names)
        visitor.visit(ast.parse(path.read_text(encoding="utf-8"), str(path)))
        graph[name] = visitor.found - {name}
    return graph


def components(graph: dict[str, set[str]]) -> list[set[str]]:
    """The strongly connected components of more than one module (Tarjan's algorithm)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[set[str]] = []

    def connect(node: str) -> None:
        index[node] = low[node] = len(index)
        stack.append(node)
        on_stack.add(node)
        for target in sorted(graph[node]):
            if target not in index:
                connect(target)
                low[node] = min(low[node], low[target])
            elif target in on_stack:
                low[node] = min(low[node], index[target])
        if low[node] == index[node]:
            component = set()
            while True:
                member = stack.pop()
                on_stack.discard(member)
                component.add(member)
                if member == node:
                    break
            if len(component) > 1:
                found.append(component)

    for node in sorted(graph):
        if node not in index:
            connect(node)
    return found


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The shortest cycle through each module that is on one (each cycle once)."""
    found: dict[frozenset[str], list[str]] = {}
    for component in components(graph):
        for start in sorted(component):
            cycle = _cycle_through(graph, component, start)
            found.setdefault(frozenset(cycle), cycle)
    return list(found.values())


def _cycle_through(graph: dict[str, set[str]], component: set[str], start: str) -> list[str]:
    """The shortest cycle through `start`, a module of a strongly connected component."""
    paths = {start: [start]}
    frontier = [start]
    while frontier:
        following = []
        for node in frontier:
            for target in sorted(graph[node] & component):
                if target == start:
                    return [*paths[node], start]
                if target not in paths:
                    paths[target] = [*paths[node], target]
                    following.append(target)
        frontier = following
    raise AssertionError(f"not a cycle: {sorted(component)}")


def test_the_graph_sees_lazy_relative_and_importlib_imports():
    graph = import_graph()
    assert len(graph) > 100
    assert "flapopt.problems.static" in graph["flapopt.cli"]  # inside a function
    assert "flapopt.plots" in graph["flapopt.problems.static"]  # from flapopt import plots
    source = """
from typing import TYPE_CHECKING
from . import sweep
from .nlp import DesignProblem
from .. import units
if TYPE_CHECKING:
    from flapopt.device import Device
else:
    import flapopt.results
def later():
    import importlib
    from flapopt.analysis import periodic
    return importlib.import_module("flapopt.plots")
"""
    visitor = _Imports("flapopt.optimize.example", False, set(module_files()))
    visitor.visit(ast.parse(source))
    assert visitor.found == {"flapopt.optimize.sweep", "flapopt.optimize.nlp", "flapopt.units",
                             "flapopt.results", "flapopt.analysis.periodic", "flapopt.plots"}


def test_the_import_graph_has_no_cycle():
    found = cycles(import_graph())
    assert not found, "import cycles:\n" + "\n".join(" -> ".join(cycle) for cycle in found)


def test_no_problem_kind_imports_another():
    """A kind is orchestration only: it imports the modules below the kinds, and none of
    those imports a kind either (only the CLI, outside flapopt.problems, runs them)."""
    graph = import_graph()
    kinds = {f"flapopt.problems.{name}" for name in KINDS}
    crossing = sorted(f"{module} -> {target}" for module in graph
                      if module.startswith("flapopt.problems")
                      for target in sorted(graph[module] & kinds))
    assert not crossing, "problem modules importing kinds: " + ", ".join(crossing)


def test_the_cycle_finder_reports_a_cycle():
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a", "d"}, "d": set()}
    assert cycles(graph) == [["a", "b", "c", "a"]]
