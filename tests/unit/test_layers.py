"""The package's layers (docs/design.md "Layers"): every module or package of a3d_bench/ sits on a
layer and imports only from layers below its own, so there is no import circle and nothing runs
back up (a lower layer reaching into the workflows or the CLI above it). Read from the code's own
imports with `ast`, function-level imports included; a new module must be given a layer here."""
from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2] / "a3d_bench"

# bottom to top; "__init__" is the package root (its version constants)
LAYERS = [
    {"__init__", "atomic", "digest", "errors", "faults", "geometry", "package_versions", "point_sampling", "provenance",
     "repo_paths", "seeds"},
    {"torch_device", "parts", "operation_frame", "viz"},
    {"sim"},
    {"tasks"},
    {"data", "llm"},
    {"models", "envs"},
    {"methods", "doctor"},
    {"scale", "results", "training"},
    {"eval"},
    {"workflows"},
    {"cli"},
]
LAYER_OF = {unit: i for i, layer in enumerate(LAYERS) for unit in layer}
# the package root's public functions (a3d_bench.evaluate) may import these units, and only inside a
# function's body: `import a3d_bench` then loads none of them, and nothing imports them at import time
ROOT_FACADE = {"eval"}
ROOT_FILE = ROOT / "__init__.py"


def _unit(path: Path) -> str:
    rel = path.relative_to(ROOT).parts
    return rel[0] if len(rel) > 1 else rel[0].removesuffix(".py")


def _module_level_nodes(tree: ast.AST):
    """Every node of `tree` outside function bodies (what runs when the module is imported)."""
    todo = [tree]
    while todo:
        node = todo.pop()
        yield node
        todo += [c for c in ast.iter_child_nodes(node)
                 if not isinstance(c, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda))]


def _imported_units(path: Path, module_level_only: bool = False) -> set[str]:
    """The a3d_bench units (top-level modules or packages) that `path` imports (`module_level_only`:
    those imported outside function bodies)."""
    package = list(path.relative_to(ROOT.parent).with_suffix("").parts[:-1])
    units = set()
    tree = ast.parse(path.read_text())
    for node in (_module_level_nodes(tree) if module_level_only else ast.walk(tree)):
        targets = []
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[:len(package) - (node.level - 1)]
                if node.module:
                    targets.append(base + node.module.split("."))
                else:  # from .. import name: each name may be a module
                    targets += [base + [a.name] for a in node.names]
            elif node.module and node.module.split(".")[0] == "a3d_bench":
                targets.append(node.module.split("."))
        elif isinstance(node, ast.Import):
            targets += [a.name.split(".") for a in node.names if a.name.split(".")[0] == "a3d_bench"]
        for t in targets:
            if t[0] != "a3d_bench":
                continue
            name = t[1] if len(t) > 1 else "__init__"
            units.add(name if name in LAYER_OF or (ROOT / name).is_dir() or (ROOT / f"{name}.py").exists()
                      else "__init__")
    return units


def _import_graph() -> dict[str, set[str]]:
    """unit -> the units it imports; the package root's function-level imports of ROOT_FACADE left
    out (test_the_package_root_reaches_up_only_inside_functions checks them)."""
    graph: dict[str, set[str]] = {}
    for path in ROOT.rglob("*.py"):
        unit = _unit(path)
        units = _imported_units(path) - {unit}
        if path == ROOT_FILE:
            units -= ROOT_FACADE - _imported_units(path, module_level_only=True)
        graph.setdefault(unit, set()).update(units)
    return graph


def test_every_unit_has_a_layer():
    missing = sorted(set(_import_graph()) - set(LAYER_OF))
    assert not missing, f"give these a3d_bench units a layer in tests/unit/test_layers.py and docs/design.md: {missing}"


def test_every_import_runs_down_the_layers():
    upward = sorted(f"{src} (layer {LAYER_OF[src]}) imports {dst} (layer {LAYER_OF[dst]})"
                    for src, dsts in _import_graph().items() if src in LAYER_OF
                    for dst in dsts if dst in LAYER_OF and LAYER_OF[dst] >= LAYER_OF[src])
    assert not upward, "imports that run sideways or back up the layers:\n" + "\n".join(upward)


def test_the_package_root_reaches_up_only_inside_functions():
    """a3d_bench.evaluate imports the eval layer when it is called: never at import time, and
    `import a3d_bench` loads no unit above layer 0."""
    assert not _imported_units(ROOT_FILE, module_level_only=True) & ROOT_FACADE, \
        "a3d_bench/__init__.py imports the eval layer at module level: move the import into the function"
    assert {u for u in _imported_units(ROOT_FILE) if LAYER_OF.get(u, 0) > 0} <= ROOT_FACADE
    code = ("import sys, a3d_bench; callable(a3d_bench.evaluate) or sys.exit(3); "
            "print(sorted(m for m in sys.modules if m.startswith('a3d_bench.')))")
    loaded = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert loaded.strip() == "[]", f"import a3d_bench loaded {loaded}"


def test_a_module_level_import_up_from_the_root_is_caught(monkeypatch):
    """Negative control: the same import at module level in the package root is an upward import."""
    code = "from .eval.api import evaluate\n"
    monkeypatch.setattr(Path, "read_text", lambda self, *a, **k: code if self == ROOT_FILE else Path.open(self).read())
    assert _imported_units(ROOT_FILE, module_level_only=True) == {"eval"}
    assert "eval" in _import_graph()["__init__"]


@pytest.mark.parametrize("code, expected", [
    ("from ..eval.protocol import run_episode", {"eval"}),
    ("from .. import torch_device as draws", {"torch_device"}),
    ("from .. import BENCHMARK_VERSION", {"__init__"}),
    ("import a3d_bench.cli", {"cli"}),
    ("def f():\n    from ..workflows.generate import generate", {"workflows"}),
])
def test_the_reader_sees_each_kind_of_import(tmp_path, code, expected, monkeypatch):
    """Negative control: the import reader finds relative, absolute and function-level imports."""
    fake = ROOT / "data" / "_layer_probe.py"
    monkeypatch.setattr(Path, "read_text", lambda self, *a, **k: code if self == fake else Path.open(self).read())
    assert _imported_units(fake) == expected
