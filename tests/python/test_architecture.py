"""The package's layering (issue 17: one home per concept, homes in layers).

- No import circle among the modules of the sandswim package: a module's
  relative imports, ``from . import x`` counted as an import of ``x`` (a
  sibling module) and ``from .m import name`` as one of ``m``, form no cycle.
- No source file of the project over 800 lines unless it says why (a
  ``one concept:`` line in its first 40 lines).
Reference: the architecture's own rule (ARCHITECTURE.md); no tolerance.
"""

import ast
import pathlib
import sys

import pytest

from conftest import SOURCE

sandswim = pytest.importorskip("sandswim")
PACKAGE = pathlib.Path(sandswim.__file__).parent


def module_graph(root):
    mods = {}
    for f in root.rglob("*.py"):
        rel = f.relative_to(root.parent).with_suffix("")
        name = ".".join(rel.parts)
        mods[name[:-9] if name.endswith(".__init__") else name] = f
    edges = {m: set() for m in mods}
    for m, f in mods.items():
        base = m.split(".") if f.name == "__init__.py" else m.split(".")[:-1]
        for node in ast.walk(ast.parse(f.read_text())):
            if isinstance(node, ast.ImportFrom) and node.level:
                parts = base[:len(base) - (node.level - 1)] if node.level > 1 else base
                target = ".".join(parts + ([node.module] if node.module else []))
                names = [f"{target}.{a.name}" for a in node.names]
                edges[m] |= {n for n in names if n in mods}
                if any(n not in mods for n in names) and target in mods and target != m:
                    edges[m].add(target)
    return edges


def cycles(edges):
    sys.setrecursionlimit(10000)
    color, found = {}, []

    def visit(u, stack):
        color[u] = 1
        stack.append(u)
        for v in sorted(edges[u]):
            if color.get(v) == 1:
                found.append(stack[stack.index(v):] + [v])
            elif not color.get(v):
                visit(v, stack)
        stack.pop()
        color[u] = 2
    for m in sorted(edges):
        if not color.get(m):
            visit(m, [])
    return found


def test_the_package_has_no_import_circle():
    edges = module_graph(PACKAGE)
    assert {"sandswim.scene.model", "sandswim.sweep.profile", "sandswim.beds.files",
            "sandswim.lammps_deck"} <= set(edges)
    assert not cycles(edges), [" -> ".join(c) for c in cycles(edges)]


def test_the_scene_writers_import_the_model_never_the_reverse():
    edges = module_graph(PACKAGE)
    assert "sandswim.scene.model" in edges["sandswim.scene.lammps_writer"]
    assert not {m for m in edges["sandswim.scene.model"] if m.startswith("sandswim.scene.")}


def test_no_source_file_over_800_lines_without_saying_why():
    long = []
    for pattern in ("src/**/*.py", "src/**/*.cpp", "src/**/*.h", "bench/*.py", "tests/**/*.py",
                    "tests/**/*.cpp"):
        for f in SOURCE.glob(pattern):
            lines = f.read_text(errors="replace").splitlines()
            if len(lines) > 800 and not any("one concept:" in ln for ln in lines[:40]):
                long.append(f"{f.relative_to(SOURCE)}: {len(lines)} lines")
    assert not long, long
