"""A published benchmark-1.0 training set rebuilds on this install (issue 56 item 1): the first
episodes of the committed a3d-screw-train 5.0.0, regenerated from its committed manifest's own
config in a scratch folder, have the digests its manifest lists, episode by episode. Only the card
and the manifest are committed (the data file is 0.3 GB), so this is the check a reader can run
in minutes: `a3d-bench dataset check-rebuild datasets/a3d-screw-train/5.0.0 --episodes 3`."""
from __future__ import annotations

import json
from pathlib import Path

from a3d_bench.workflows.rebuild_check import check_rebuild

ROOT = Path(__file__).resolve().parents[2]
CARD = ROOT / "datasets" / "a3d-screw-train" / "5.0.0"


def test_the_published_screw_set_rebuilds_episode_for_episode():
    man = json.loads((CARD / "manifest.json").read_text())
    assert man["benchmark_version"] == "1.0" and man["config"]["split"] == "train"
    assert len(man["episode_digests"]) == man["episodes"] and man["samples"] >= 10_000
    result = check_rebuild(CARD, episodes=3)
    assert result["matches"], result["problems"]
    assert result["rows"] == sum(int(e.split(":")[0]) for e in man["episode_digests"][:3])
