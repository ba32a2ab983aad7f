"""scripts/tag_releases.sh makes the project's recorded git tags in a clone that lacks them (docs
and refusal messages name the tag `benchmark-0.4`), leaves a correct one alone and refuses a tag
that points elsewhere. Run on a real clone of this repository without its tags."""
from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SCRIPT = REPO / "scripts" / "tag_releases.sh"


def _git(cwd: Path, *args: str) -> str:
    return subprocess.run(["git", *args], cwd=cwd, check=True, capture_output=True, text=True).stdout.strip()


def _recorded() -> list[tuple[str, str]]:
    out = []
    for line in SCRIPT.read_text().splitlines():
        parts = line.strip().strip('"').split()
        if len(parts) >= 2 and len(parts[1]) == 40 and parts[0][0].isalpha() and line.strip().startswith('"'):
            out.append((parts[0], parts[1]))
    return out


@pytest.fixture
def clone(tmp_path):
    if subprocess.run(["git", "rev-parse", "--git-dir"], cwd=REPO, capture_output=True).returncode:
        pytest.skip("not a git checkout")
    d = tmp_path / "clone"
    subprocess.run(["git", "clone", "-q", "--no-tags", str(REPO), str(d)], check=True)
    for _tag, commit in _recorded():
        if subprocess.run(["git", "cat-file", "-e", f"{commit}^{{commit}}"], cwd=d).returncode:
            pytest.skip(f"this checkout's history lacks {commit[:7]} (a shallow clone)")
    return d


def test_recorded_tags_are_made_then_kept(clone):
    tags = _recorded()
    assert tags and tags[0][0] == "benchmark-0.4"
    assert _git(clone, "tag", "-l") == ""
    first = subprocess.run(["bash", str(SCRIPT)], cwd=clone, capture_output=True, text=True)
    assert first.returncode == 0, first.stderr
    for tag, commit in tags:
        assert _git(clone, "rev-parse", f"{tag}^{{commit}}") == commit
        assert _git(clone, "cat-file", "-t", tag) == "tag", "annotated, as a release tag is"
        assert f"{tag}: made at {commit[:7]}" in first.stdout
    again = subprocess.run(["bash", str(SCRIPT)], cwd=clone, capture_output=True, text=True)
    assert again.returncode == 0 and f"{tags[0][0]}: present" in again.stdout


def test_a_tag_at_another_commit_is_refused(clone):
    tag, commit = _recorded()[0]
    _git(clone, "tag", tag, "HEAD")
    if _git(clone, "rev-parse", "HEAD") == commit:
        pytest.skip("HEAD is the tagged commit")
    r = subprocess.run(["bash", str(SCRIPT)], cwd=clone, capture_output=True, text=True)
    assert r.returncode == 1 and f"the record says {commit[:7]}" in r.stderr
    assert _git(clone, "rev-parse", f"{tag}^{{commit}}") == _git(clone, "rev-parse", "HEAD"), "left as it was"
