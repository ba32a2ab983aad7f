"""An install that works from anywhere (issue 57): the wheel built from this checkout carries the
package and the top-level assets/ (as the package data a3d_bench_assets: the catalogs, their meshes
and the shipped checkpoints), and, installed into a folder of its own and run from an empty folder
outside the checkout, finds the catalog, catalog 2.0.0 and the checkpoints, runs its command line,
and refuses to write what belongs to a checkout (the published catalog's rebuild, the committed
ledger) into the install. The packaging lists of pyproject.toml are checked against the tree first
(fast): a new sub-package or a new kind of asset file must be listed there, or the wheel lacks it."""
from __future__ import annotations

import fnmatch
import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

import pytest

tomllib = pytest.importorskip("tomllib")  # Python 3.11+

ROOT = Path(__file__).resolve().parents[2]
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
ASSET_FILES = sorted(p.relative_to(ROOT / "assets").as_posix() for p in (ROOT / "assets").rglob("*") if p.is_file())
PY_FILES = sorted(p.relative_to(ROOT).as_posix() for p in (ROOT / "a3d_bench").rglob("*.py"))


def test_pyproject_lists_every_subpackage_and_every_asset_file():
    packages = {p.parent.relative_to(ROOT).as_posix().replace("/", ".")
                for p in (ROOT / "a3d_bench").rglob("__init__.py")}
    assert set(PYPROJECT["packages"]) == packages | {"a3d_bench_assets"}, \
        "list every sub-package of a3d_bench in pyproject.toml's [tool.setuptools] packages"
    assert PYPROJECT["package-dir"] == {"a3d_bench_assets": "assets"}
    patterns = PYPROJECT["package-data"]["a3d_bench_assets"]
    # setuptools' globs: * does not cross a folder, as fnmatch's does; compare folder depth too
    unshipped = [f for f in ASSET_FILES if not any(fnmatch.fnmatch(f, p) and f.count("/") == p.count("/")
                                                   for p in patterns)]
    assert not unshipped, f"assets/ files the wheel would leave out (add a pattern to package-data): {unshipped[:5]}"


PROBE = r"""
import json, sys
from pathlib import Path
import a3d_bench
from a3d_bench import repo_paths
from a3d_bench.parts.catalog import PUBLISHED_ROOTS, Catalog, build_catalog
from a3d_bench.parts.spec import CatalogError
from a3d_bench.methods.a3d import A3DSupport
from a3d_bench.methods.checkpointed import CHECKPOINT_DIR
from a3d_bench.eval import locked_tier

out = {"package": a3d_bench.__file__, "checkout": repo_paths.CHECKOUT_ROOT and str(repo_paths.CHECKOUT_ROOT),
       "assets": str(repo_paths.assets_root()), "checkpoint_dir": str(CHECKPOINT_DIR)}
cat = Catalog.load()
out["default"] = {"root": str(cat.root), "version": cat.catalog_version, "parts": len(cat.parts),
                  "problems": cat.verify()}
cat1 = Catalog.load(PUBLISHED_ROOTS["1.1.0"])
out["1.1.0"] = {"root": str(cat1.root), "version": cat1.catalog_version, "parts": len(cat1.parts),
                "problems": cat1.verify()}
out["checkpoint"] = {}
for task in ("screw", "push", "pull", "pickup"):
    m = A3DSupport()
    try:
        m.bind(task)
        out["checkpoint"][task] = {"bound": str(m.path), "sha256": m.checkpoint_sha256}
    except Exception as e:  # a task without a shipped checkpoint: the error names the install's folder
        out["checkpoint"][task] = {"error": str(e)}
try:
    build_catalog()
    out["rebuild"] = "wrote into the install"
except CatalogError as e:
    out["rebuild"] = str(e)
try:
    locked_tier.open_final_run({}, {}, Path("runs/x"), "me", "why", ledger=locked_tier.DEFAULT_LEDGER)
    out["ledger"] = "opened"
except locked_tier.TestTierLocked as e:
    out["ledger"] = str(e)
out["default_ledger"] = locked_tier.DEFAULT_LEDGER
print(json.dumps(out))
"""


def _run(args, **kw) -> subprocess.CompletedProcess:
    return subprocess.run(args, capture_output=True, text=True, timeout=240, **kw)


@pytest.fixture(scope="module")
def installed_wheel():
    """(the wheel, the --target folder it is installed into, an empty folder outside the checkout,
    the environment that sees the install and not the checkout); removed afterwards."""
    with tempfile.TemporaryDirectory(prefix="a3d-wheel-") as tmp:
        tmp = Path(tmp)
        src = tmp / "src"  # the build runs on a copy: it writes build/ and *.egg-info beside its sources
        src.mkdir()
        for name in ("pyproject.toml", "README.md", "LICENSE"):
            shutil.copy2(ROOT / name, src / name)
        shutil.copytree(ROOT / "a3d_bench", src / "a3d_bench", ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
        shutil.copytree(ROOT / "assets", src / "assets")
        pip = [sys.executable, "-m", "pip", "--disable-pip-version-check", "--no-input"]
        r = _run(pip + ["wheel", "--no-deps", "--no-build-isolation", "--no-index", "-w", str(tmp / "dist"), "."],
                 cwd=src)
        assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
        shutil.rmtree(src)
        wheel = next((tmp / "dist").glob("a3d_bench-*.whl"))
        site = tmp / "site"
        r = _run(pip + ["install", "--no-deps", "--no-index", "--target", str(site), str(wheel)])
        assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
        elsewhere = tmp / "elsewhere"
        elsewhere.mkdir()
        env = {k: v for k, v in os.environ.items() if k not in ("A3D_CATALOG", "PYTHONPATH")}
        env |= {"PYTHONPATH": str(site), "OMP_NUM_THREADS": "1"}
        yield wheel, site, elsewhere, env


@pytest.mark.timeout(300)
def test_the_wheel_carries_the_package_and_the_assets(installed_wheel):
    wheel, *_ = installed_wheel
    names = set(zipfile.ZipFile(wheel).namelist())
    assert set(PY_FILES) <= names, sorted(set(PY_FILES) - names)[:5]
    shipped = {f"a3d_bench_assets/{f}" for f in ASSET_FILES}
    assert shipped <= names, sorted(shipped - names)[:5]
    assert not {n for n in names if n.startswith("assets/")}, "assets/ must be installed as a3d_bench_assets"
    # the two catalogs (the shipped checkpoints and their cards are among ASSET_FILES, checked above)
    assert {"a3d_bench_assets/catalogs/2.0.0/catalog.json", "a3d_bench_assets/catalogs/1.1.0/catalog.json"} <= names


@pytest.mark.timeout(300)
def test_installed_wheel_runs_from_an_empty_folder_outside_the_checkout(installed_wheel):
    _, site, elsewhere, env = installed_wheel
    r = _run([sys.executable, "-c", PROBE], cwd=elsewhere, env=env)
    assert r.returncode == 0, r.stderr[-3000:]
    out = json.loads(r.stdout.strip().splitlines()[-1])
    site = site.resolve()
    assert Path(out["package"]).resolve().is_relative_to(site), f"imported {out['package']}, not the install"
    assert out["checkout"] is None
    assets = site / "a3d_bench_assets"
    assert Path(out["assets"]) == assets and Path(out["checkpoint_dir"]) == assets / "checkpoints"

    assert out["default"]["root"] == str(assets / "catalogs" / "2.0.0") and out["default"]["version"] == "2.0.0"
    assert out["default"]["parts"] > 0 and out["default"]["problems"] == []
    assert out["1.1.0"]["root"] == str(assets / "catalogs" / "1.1.0") and out["1.1.0"]["version"] == "1.1.0"
    assert out["1.1.0"]["parts"] > 0 and out["1.1.0"]["problems"] == []

    # each task's A3D loads from the install's copy of the checkout's shipped file (the same bytes);
    # a task with none shipped names where one would lie and how to make one
    for task, got in out["checkpoint"].items():
        ours = ROOT / "assets" / "checkpoints" / f"a3d-{task}.pt"
        if ours.is_file():
            assert got.get("bound") == str(assets / "checkpoints" / ours.name), got
            assert got["sha256"] == hashlib.sha256(ours.read_bytes()).hexdigest()
        else:
            assert str(assets / "checkpoints" / ours.name) in got["error"] and "a3d-bench train" in got["error"], got

    # what is about a checkout asks for a path instead of writing into the install
    assert "--out DIR" in out["rebuild"], out["rebuild"]
    assert out["default_ledger"] is None and "--ledger PATH" in out["ledger"], out["ledger"]
    expected = ["catalogs"] + (["checkpoints"] if any((ROOT / "assets" / "checkpoints").glob("*.pt")) else [])
    assert sorted(p.name for p in assets.iterdir() if p.name != "__pycache__") == expected


@pytest.mark.timeout(300)
def test_installed_command_line_lists_and_verifies_the_catalog(installed_wheel):
    _, site, elsewhere, env = installed_wheel
    cli = [sys.executable, "-m", "a3d_bench.cli"]
    r = _run(cli + ["assets", "verify"], cwd=elsewhere, env=env)
    assert r.returncode == 0 and "match catalog 2.0.0" in r.stdout, r.stdout + r.stderr[-2000:]
    r = _run(cli + ["--catalog", str(site / "a3d_bench_assets" / "catalogs" / "1.1.0"), "assets", "list"],
             cwd=elsewhere, env=env)
    assert r.returncode == 0 and r.stdout.startswith("catalog 1.1.0"), r.stdout[:500] + r.stderr[-2000:]
    r = _run(cli + ["benchmark", "--final", "--methods", "heuristic", "--requested-by", "me", "--reason", "why"],
             cwd=elsewhere, env=env)
    assert r.returncode != 0 and "--ledger PATH" in r.stdout + r.stderr, r.stdout + r.stderr[-2000:]
    assert not list(elsewhere.iterdir()), "the refused final run wrote files"
