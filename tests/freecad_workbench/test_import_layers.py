"""The workbench package imports in one direction: no module reaches itself
again through its imports (function-level imports included), and the
document layer imports no GUI module. Read from the sources with ast, so it
runs without FreeCAD."""

import ast
import os

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
PACKAGE = os.path.join(HERE, "..", "..", "freecad_workbench", "shotpaint_freecad")

# What a document (also headless, also from scripts) needs; the rest is GUI.
DOCUMENT_LAYER = {"__init__", "document", "palette", "results", "storage", "threemf", "importer",
                  "view_hook"}


def package_imports(folder):
    """{module: {module of the same package it imports, anywhere in it}}."""
    modules = {f[:-3] for f in os.listdir(folder) if f.endswith(".py")}
    graph = {}
    for m in modules:
        tree = ast.parse(open(os.path.join(folder, m + ".py"), encoding="utf-8").read(), m)
        found = set()
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom):
                if node.level == 1 and node.module is None:  # from . import a, b
                    found |= {a.name for a in node.names}
                elif node.level == 1:  # from .a import b
                    found.add(node.module.split(".")[0])
                elif node.level == 0 and (node.module or "").startswith("shotpaint_freecad"):
                    rest = node.module.split(".")[1:]
                    found |= {rest[0]} if rest else {a.name for a in node.names}
            elif isinstance(node, ast.Import):
                for a in node.names:
                    parts = a.name.split(".")
                    if parts[0] == "shotpaint_freecad" and len(parts) > 1:
                        found.add(parts[1])
        graph[m] = {x for x in found if x in modules and x != m}
    return graph


def find_cycle(graph):
    """One cycle as a list of modules (first repeated at the end), or None."""
    state = {}

    def visit(m, path):
        state[m] = "open"
        for n in sorted(graph[m]):
            if state.get(n) == "open":
                return path[path.index(n):] + [n]
            if n not in state:
                cycle = visit(n, path + [n])
                if cycle:
                    return cycle
        state[m] = "done"
        return None

    for m in sorted(graph):
        if m not in state:
            cycle = visit(m, [m])
            if cycle:
                return cycle
    return None


def test_the_workbench_has_no_import_cycle():
    graph = package_imports(PACKAGE)
    assert {"document", "view_provider", "gui_panels", "gui_commands"} <= set(graph)
    assert find_cycle(graph) is None, " -> ".join(find_cycle(graph))


def test_the_document_layer_imports_nothing_of_the_gui():
    graph = package_imports(PACKAGE)
    assert DOCUMENT_LAYER <= set(graph)
    for m in sorted(DOCUMENT_LAYER):
        gui = sorted(graph[m] - DOCUMENT_LAYER)
        assert not gui, f"{m} imports GUI modules {gui}"


def test_the_checker_sees_cycles_through_function_level_imports(tmp_path):
    (tmp_path / "a.py").write_text("from . import b\n")
    (tmp_path / "b.py").write_text("def f():\n    from .c import g\n    return g\n")
    (tmp_path / "c.py").write_text("import os\n\ndef g():\n    from shotpaint_freecad import a\n")
    (tmp_path / "d.py").write_text("from . import a\n")
    graph = package_imports(str(tmp_path))
    assert graph == {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}
    assert find_cycle(graph) == ["a", "b", "c", "a"]
    (tmp_path / "c.py").write_text("def g():\n    pass\n")
    assert find_cycle(package_imports(str(tmp_path))) is None


if __name__ == "__main__":
    raise SystemExit(pytest.main([__file__, "-q"]))
