#!/usr/bin/env bash
# The project's git tags, for a clone that lacks them (a copy without tags, a fetch that did not bring
# them): each tag below is made, annotated, at its commit when it is missing, and checked when present.
# The list is the record (docs/versions.md "Git tags"); a release adds its line here when it is tagged.
# Usage: bash scripts/tag_releases.sh   (exit 1 if a present tag points elsewhere)
set -euo pipefail
cd "$(git rev-parse --show-toplevel)"
tags=(
  "benchmark-0.4 1ef3390b568e9b898c4f9f154fdd9364f4b8e87b the last commit of benchmark 0.3/0.4 (leaderboard/v0.3, the 0.x checkpoints)"
)
status=0
# an annotated tag needs a tagger: this clone's identity, or the project's where it has none
git config user.email > /dev/null || export GIT_COMMITTER_NAME="a3d-bench tag_releases.sh" GIT_COMMITTER_EMAIL="a3d-bench@invalid"
for line in "${tags[@]}"; do
  read -r tag commit why <<< "$line"
  if ! git cat-file -e "$commit^{commit}" 2>/dev/null; then
    echo "$tag: commit $commit is not in this clone (fetch the full history first)" >&2; status=1; continue
  fi
  if have=$(git rev-parse -q --verify "refs/tags/$tag^{commit}"); then
    if [ "$have" = "$commit" ]; then echo "$tag: present at ${commit:0:7}"
    else echo "$tag: points at ${have:0:7}, the record says ${commit:0:7}" >&2; status=1; fi
  else
    git tag -a "$tag" "$commit" -m "$tag: $why"
    echo "$tag: made at ${commit:0:7}"
  fi
done
exit $status
