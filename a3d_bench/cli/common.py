"""What the command groups share: the backend options, the exit-2 usage error, the catalog loader and the key=value parser."""
from __future__ import annotations

import json
from pathlib import Path
from typing import Optional

import typer

from ..parts.spec import CatalogError

ROOT_OPT = typer.Option(None, "--root", help="catalog folder (default: the shipped catalog, assets/catalogs/2.0.0)")


def backend_opt():
    return typer.Option("local", "--backend", help="local (worker processes here) | ray (Ray actors, this machine or "
                        "a cluster; the optional extra a3d-bench[ray])")


def address_opt():
    return typer.Option(None, "--address", help="ray: an existing cluster's address (e.g. auto, host:6379, "
                        "ray://host:10001); default: start a local one")


def cpus_opt():
    return typer.Option(1.0, "--cpus-per-worker", help="ray: Ray CPUs each worker reserves")


def threads_opt():
    return typer.Option(1, "--torch-threads", help="ray: torch threads inside each worker")


def ray_options(backend: str, address, workers: int, cpus: float, threads: int):
    """RayOptions for --backend ray (None for local); a bad backend or option exits 2 with its name."""
    from ..scale.ray_backend import BackendError, RayOptions, check_backend

    try:
        check_backend(backend)
        if backend != "ray":
            if address is not None:
                fail("--address is for --backend ray")
            return None
        return RayOptions(address=address, workers=workers, cpus_per_worker=cpus, torch_threads=threads)
    except BackendError as e:
        fail(str(e))


def fail(msg: str) -> None:
    typer.secho(f"error: {msg}", fg="red", err=True)
    raise typer.Exit(2)


def catalog(root: Optional[Path]):
    from ..parts.catalog import Catalog

    try:
        return Catalog.load(root)
    except CatalogError as e:
        fail(str(e))


def parse_pairs(pairs: list[str], what: str) -> dict:
    out = {}
    for p in pairs:
        if "=" not in p:
            fail(f"{what} {p!r} must look like key=value")
        k, v = p.split("=", 1)
        try:
            out[k] = json.loads(v)
        except json.JSONDecodeError:
            out[k] = v
    return out
