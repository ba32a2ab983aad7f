"""`a3d-bench doctor`: checks the installation; each check reports pass/fail and the fix when it fails."""
from __future__ import annotations

import importlib
import platform
from dataclasses import dataclass
from typing import Callable

VERSIONED = ("mani_skill", "sapien", "torch", "h5py", "rerun", "pandas", "typer", "trimesh", "numpy", "gymnasium")


@dataclass(frozen=True)
class Check:
    name: str
    ok: bool
    detail: str
    fix: str = ""


def _versions() -> Check:
    found, missing = [], []
    for mod in VERSIONED:
        try:
            m = importlib.import_module(mod)
            found.append(f"{mod} {getattr(m, '__version__', '?')}")
        except Exception as e:  # noqa: BLE001 - report any import failure
            missing.append(f"{mod} ({type(e).__name__}: {e})")
    detail = f"python {platform.python_version()}; " + ", ".join(found)
    if missing:
        return Check("packages", False, detail + "; missing: " + ", ".join(missing),
                     "run `make test` (or `bash scripts/setup.sh`) to create .venv with the pinned dependencies")
    return Check("packages", True, detail)


def _torch_cpu() -> Check:
    import torch

    cuda = torch.cuda.is_available()
    return Check("torch", True, f"torch {torch.__version__}, CUDA available: {cuda}")


def _render_device() -> Check:
    fix = ("install Mesa >= 24.3 lavapipe: add bookworm-backports and "
           "`apt-get install -t bookworm-backports mesa-vulkan-drivers` (scripts/setup.sh does this)")
    try:
        import sapien.render

        summary = sapien.render.get_device_summary()
    except Exception as e:  # noqa: BLE001
        return Check("render device", False, f"{type(e).__name__}: {e}", fix)
    devices = [ln.split(":", 1)[1].strip() for ln in summary.splitlines() if ln.startswith("GPU:")]
    supported = "Supported: 1" in summary
    if not devices or not supported:
        return Check("render device", False, f"no usable Vulkan device ({summary.strip()!r})", fix)
    kind = "software (lavapipe, CPU)" if any("llvmpipe" in d for d in devices) else "GPU"
    return Check("render device", True, f"SAPIEN found {', '.join(devices)} [{kind}]")


def _catalog() -> Check:
    from .parts.catalog import Catalog

    try:
        cat = Catalog.load()
    except Exception as e:  # noqa: BLE001
        return Check("part catalog", False, str(e), "run `a3d-bench assets build`")
    problems = cat.verify()
    if problems:
        return Check("part catalog", False, f"{len(problems)} file(s) differ: {problems[0]}",
                     "run `a3d-bench assets build` to regenerate, or restore the files from git")
    return Check("part catalog", True, f"catalog {cat.catalog_version}: {len(cat.parts)} parts, "
                                       f"{len(cat.furniture_types())} furniture types, hashes verified")


def _scene() -> Check:
    try:
        from .envs.part_drop import settle
        from .parts.catalog import Catalog

        cat = Catalog.load()
        pid = sorted(cat.parts)[0]
        dt, dr = settle([pid], cat, settle_s=0.5, measure_s=0.5)[pid]
        return Check("ManiSkill scene", True, f"built and stepped a scene with {pid}: drift {dt * 1000:.3f} mm, "
                                              f"{dr:.3f} deg")
    except Exception as e:  # noqa: BLE001
        return Check("ManiSkill scene", False, f"{type(e).__name__}: {e}",
                     "check the render device above; then `a3d-bench assets build`")


def _render() -> Check:
    try:
        from .parts.catalog import Catalog
        from .envs.contact_sheet import render_parts

        cat = Catalog.load()
        img = render_parts(cat, [sorted(cat.parts)[0]], size=64)[0]
        return Check("camera render", bool(img.std() > 1), f"rendered a 64x64 view, pixel std {img.std():.1f}",
                     "" if img.std() > 1 else "the renderer returned a blank image: check the Vulkan driver")
    except Exception as e:  # noqa: BLE001
        return Check("camera render", False, f"{type(e).__name__}: {e}",
                     "install the Vulkan software renderer (scripts/setup.sh) or a GPU Vulkan driver")


CHECKS: tuple[Callable[[], Check], ...] = (_versions, _torch_cpu, _render_device, _catalog, _scene, _render)


def run_checks() -> list[Check]:
    out = []
    for fn in CHECKS:
        try:
            out.append(fn())
        except Exception as e:  # noqa: BLE001
            out.append(Check(fn.__name__.strip("_"), False, f"{type(e).__name__}: {e}"))
    return out
