"""The package's layers (docs/design.md "Layers"): every module or package of a3d_bench/ sits on a
layer and imports only from layers below its own, so there is no import circle and nothing runs
back up (a lower layer reaching into the workflows or the CLI above it). Read from the code's own
imports with `ast`, function-level imports included; a new module must be given a layer here."""
from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2] / "a3d_bench"

# bottom to top; "__init__" is the package root (its version constants)
LAYERS = [
    {"__init__", "atomic", "digest", "environment", "errors", "faults", "geometry", "point_sampling", "repo_paths",
     "seeds"},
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


def _unit(path: Path) -> str:
    rel = path.relative_to(ROOT).parts
    return rel[0] if len(rel) > 1 else rel[0].removesuffix(".py")


def _imported_units(path: Path) -> set[str]:
    """The a3d_bench units (top-level modules or packages) that `path` imports."""
    package = list(path.relative_to(ROOT.parent).with_suffix("").parts[:-1])
    units = set()
    for node in ast.walk(ast.parse(path.read_text())):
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
    graph: dict[str, set[str]] = {}
    for path in ROOT.rglob("*.py"):
        unit = _unit(path)
        graph.setdefault(unit, set()).update(_imported_units(path) - {unit})
    return graph


def test_every_unit_has_a_layer():
    missing = sorted(set(_import_graph()) - set(LAYER_OF))
    assert not missing, f"give these a3d_bench units a layer in tests/unit/test_layers.py and docs/design.md: {missing}"


def test_every_import_runs_down_the_layers():
    upward = sorted(f"{src} (layer {LAYER_OF[src]}) imports {dst} (layer {LAYER_OF[dst]})"
                    for src, dsts in _import_graph().items() if src in LAYER_OF
                    for dst in dsts if dst in LAYER_OF and LAYER_OF[dst] >= LAYER_OF[src])
    assert not upward, "imports that run sideways or back up the layers:\n" + "\n".join(upward)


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
