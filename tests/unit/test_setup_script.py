"""scripts/setup.sh takes the Debian mirror for bookworm-backports from the machine's own apt
sources (scripts/debian_mirror.sh), names no host itself, and stops with a clear message where no
source serves bookworm. The apt steps never run here: the sources are a folder of the test's own
(APT_DIR), and apt-get, sudo and dpkg-query are stand-ins that record their call."""
from __future__ import annotations

import glob
import os
import re
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SETUP = REPO / "scripts" / "setup.sh"
MIRROR = REPO / "scripts" / "debian_mirror.sh"

DEBIAN_12 = """Types: deb
# http://snapshot.debian.org/archive/debian/20250520T000000Z
URIs: http://mirror.example.org/debian
Suites: bookworm bookworm-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg

Types: deb
URIs: http://mirror.example.org/debian-security
Suites: bookworm-security
Components: main
"""


def apt_dir(tmp_path: Path, sources: dict[str, str]) -> Path:
    d = tmp_path / "apt"
    (d / "sources.list.d").mkdir(parents=True)
    for name, text in sources.items():
        (d / name).write_text(text)
    return d


def mirror(d: Path) -> subprocess.CompletedProcess:
    return subprocess.run(["bash", str(MIRROR), str(d)], capture_output=True, text=True, timeout=30)


@pytest.mark.parametrize("sources, expected", [
    ({"sources.list.d/debian.sources": DEBIAN_12}, "http://mirror.example.org/debian"),
    ({"sources.list.d/a.sources": "Types: deb\nURIs: https://off.example/debian\nSuites: bookworm\nEnabled: no\n\n"
                                  "Types: deb-src deb\nURIs: cdrom:/x/ https://on.example/debian/\n"
                                  "Suites:\n bookworm\n bookworm-updates\nComponents: main\n"},
     "https://on.example/debian"),  # a disabled stanza skipped; a folded Suites field; the http(s) URI of several
    ({"sources.list": "# deb http://old.example/debian bookworm main\ndeb cdrom:[Debian 12]/ bookworm main\n"
                      "deb [arch=amd64 signed-by=/k.gpg] http://one.example/debian/ bookworm main non-free-firmware\n"},
     "http://one.example/debian"),  # the one-line format, with options; comments and cdrom lines skipped
    ({"sources.list.d/debian.sources": "Types: deb\nURIs: http://x.example/debian\nSuites: bookworm-security\n",
      "sources.list.d/extra.list": "deb http://two.example/debian bookworm main\n"}, "http://two.example/debian"),
])
def test_the_mirror_comes_from_the_apt_sources(tmp_path, sources, expected):
    run = mirror(apt_dir(tmp_path, sources))
    assert run.returncode == 0 and run.stdout.strip() == expected, run


@pytest.mark.parametrize("sources", [
    {},
    {"sources.list.d/debian.sources": "Types: deb\nURIs: http://x.example/debian-security\nSuites: bookworm-security\n"},
    {"sources.list": "deb cdrom:[Debian 12]/ bookworm main\ndeb-src http://x.example/debian bookworm main\n"},
    {"sources.list.d/debian.sources": "Types: deb\nURIs: http://x.example/debian\nSuites: bookworm\nEnabled: no\n"},
])
def test_no_source_serving_bookworm_is_exit_1(tmp_path, sources):
    run = mirror(apt_dir(tmp_path, sources))
    assert run.returncode == 1 and run.stdout == "", run


def test_setup_names_no_host():
    code = [line for line in SETUP.read_text().splitlines() if not line.lstrip().startswith("#")]
    assert not [line for line in code if re.search(r"://|\bdeb\.debian\.org\b", line)]


@pytest.fixture()
def stand_ins(tmp_path):
    """PATH with apt-get, sudo and dpkg-query stand-ins: dpkg-query knows no Mesa (so the set-up
    wants lavapipe), apt-get records its call and fails (so nothing after it runs)."""
    if glob.glob("/usr/share/vulkan/icd.d/nvidia_icd*.json") + glob.glob("/etc/vulkan/icd.d/nvidia_icd*.json"):
        pytest.skip("a GPU Vulkan driver is installed: the set-up skips the Mesa step")
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    calls = tmp_path / "calls"
    for name, body in {"dpkg-query": "exit 1", "sudo": 'exec "$@"',
                       "apt-get": f'echo "apt-get $*" >> {calls}; exit 97'}.items():
        (bin_dir / name).write_text(f"#!/usr/bin/env bash\n{body}\n")
        (bin_dir / name).chmod(0o755)
    env = {**os.environ, "PATH": f"{bin_dir}:{os.environ['PATH']}", "VENV": str(tmp_path / "venv"),
           "PYTHON": "false"}  # belt and braces: were the Mesa step skipped, no virtualenv could be made
    return env, calls


def setup(env, d: Path) -> subprocess.CompletedProcess:
    return subprocess.run(["bash", str(SETUP)], env={**env, "APT_DIR": str(d)}, capture_output=True, text=True,
                          timeout=60)


def test_setup_stops_with_a_message_without_a_mirror(tmp_path, stand_ins):
    env, calls = stand_ins
    d = apt_dir(tmp_path, {"sources.list.d/debian.sources": "Types: deb\nURIs: http://x.example/s\nSuites: bookworm-security\n"})
    run = setup(env, d)
    assert run.returncode == 1, run
    assert "no apt source of this machine" in run.stderr and "serves Debian's suite bookworm" in run.stderr, run.stderr
    assert not calls.exists(), "apt-get must not run"
    assert not (d / "sources.list.d" / "bookworm-backports.sources").exists()


def test_setup_adds_backports_from_the_machines_mirror_once(tmp_path, stand_ins):
    env, calls = stand_ins
    d = apt_dir(tmp_path, {"sources.list.d/debian.sources": DEBIAN_12})
    backports = d / "sources.list.d" / "bookworm-backports.sources"
    runs = []
    for _ in range(2):  # the second run finds the backports source and leaves it as it is
        runs.append(setup(env, d))
        assert runs[-1].returncode == 97, runs[-1]  # the stand-in apt-get stops the script right there
        assert backports.read_text() == ("Types: deb\nURIs: http://mirror.example.org/debian\nSuites: bookworm-backports\n"
                                         "Components: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n")
    assert ["adding bookworm-backports from http://mirror.example.org/debian" in r.stdout for r in runs] == [True, False]
    assert calls.read_text().splitlines() == ["apt-get update -qq", "apt-get update -qq"]
