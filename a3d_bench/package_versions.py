"""The software a result was made with: the installed versions of the packages that can change what
an episode does (the simulator, the numerics, the geometry and the learned methods' stack).

Stored in every evaluation's config.json (`environment`) beside the identity, not in it: a package
upgrade is recorded so that a moved number can be traced, but it does not make a stored cell stale
(cells are compared on what the benchmark controls: task, method, checkpoint, benchmark version).
"""
from __future__ import annotations

import platform
from importlib import metadata

# distributions whose version can change an episode's outcome or a method's decision
RESULT_PACKAGES = ("mani-skill", "sapien", "torch", "numpy", "scipy", "trimesh", "gymnasium", "h5py",
                   "fpsample", "fast-simplification", "diffusers", "pandas", "pyarrow")


def package_versions(packages: tuple[str, ...] = RESULT_PACKAGES) -> dict[str, str]:
    """{"python": ..., distribution: installed version or "not installed"} for `packages`."""
    out = {"python": platform.python_version()}
    for name in packages:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out
