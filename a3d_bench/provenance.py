"""What a stored record is, declared once per record kind: a result cell's identity, a dataset's
generate config (and the data sampler settings it shares), an A3D or DP3 checkpoint's model config.

Each `RecordKind` says
- `locations`: entries that name where a file lies, each beside the entry with the digest of what it
  holds: two records whose digests agree are the same whatever the paths (a clone elsewhere, a
  checkpoint moved), and a location without its digest is all that tells two files apart, so it stays;
- `added`: the fields added after records of the kind were first stored, each with the value an
  older record is read at (`read`) and, where `omit_at_default`, the value writers leave out
  (`written`: an older record's bytes and identity stay as they were).

Every reader that compares two records (a results folder's resume, a benchmark cell's staleness,
cell adoption and reproduction, the table's rows, a dataset's resume, loading a checkpoint) calls
`differences` or `read` here; the purposes name the parts each compares (`CELL_STALE` ...). What a
method's settings are is the method's own `identity(task)`; a `revision` on it marks a change of
behaviour that no setting shows (a fixed bug), and reads as FIRST_REVISION where a record has none.
tests/unit/test_provenance.py holds every rule, one table per record kind.
"""
from __future__ import annotations

import copy
import json
from dataclasses import dataclass, field
from typing import Any

Path_ = tuple[str, ...]

FIRST_REVISION = 1  # a method's revision on a task it never changed on, and that of a record stored before revisions


@dataclass(frozen=True)
class Added:
    """A field added after records existed: `default` is what an older record was made with.
    `unless`: the default applies only where that other field is missing too (two fields that came
    together, e.g. A3D's displacement and its KL free bits)."""
    path: Path_
    default: Any
    since: str
    unless: Path_ | None = None


@dataclass(frozen=True)
class RecordKind:
    name: str
    locations: dict[Path_, Path_] = field(default_factory=dict)
    added: tuple[Added, ...] = ()
    omit_at_default: bool = False

    def read(self, record: dict) -> dict:
        """`record` with every added field it lacks set to the value it was made with."""
        out = copy.deepcopy(record)
        for a in self.added:
            if _has(record, a.path) or (a.unless is not None and _has(record, a.unless)):
                continue
            _set(out, a.path, copy.deepcopy(a.default))
        return out

    def written(self, record: dict) -> dict:
        """`record` as a writer stores it: where `omit_at_default`, the added fields at their
        default are left out (so an older record's identity and bytes stay as they were)."""
        out = copy.deepcopy(record)
        if self.omit_at_default:
            for a in self.added:
                if _has(out, a.path) and _get(out, a.path) == a.default:
                    _del(out, a.path)
        return out

    def without_locations(self, record: dict) -> dict:
        """`record` less each location entry whose digest it holds (the digest is compared instead)."""
        out = json.loads(json.dumps(record, default=str))
        for path, digest in self.locations.items():
            if _has(out, path) and _get(record, digest):
                _del(out, path)
        return out

    def comparable(self, record: dict, keys: tuple[str, ...] | None = None) -> dict:
        """The part of `record` (its top-level `keys`, or all) that decides whether two records are the same."""
        out = self.without_locations(self.read(record or {}))
        return out if keys is None else {k: out.get(k) for k in keys}

    def differences(self, old: dict, new: dict, keys: tuple[str, ...] | None = None) -> list[str]:
        """The dotted names of the entries in which `old` and `new` differ (over both records' entries)."""
        a, b = flatten(self.comparable(old, keys)), flatten(self.comparable(new, keys))
        return sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))


def flatten(d: dict, prefix: str = "") -> dict:
    """A nested dict as one level, its keys joined by dots ({"a": {"b": 1}} -> {"a.b": 1}; an empty
    dict adds nothing, as a missing one)."""
    out = {}
    for k, v in (d or {}).items():
        if isinstance(v, dict):
            out.update(flatten(v, f"{prefix}{k}."))
        else:
            out[f"{prefix}{k}"] = v
    return out


def _has(d, path: Path_) -> bool:
    for k in path:
        if not isinstance(d, dict) or k not in d:
            return False
        d = d[k]
    return True


def _get(d, path: Path_):
    for k in path:
        if not isinstance(d, dict) or k not in d:
            return None
        d = d[k]
    return d


def _set(d: dict, path: Path_, value) -> None:
    for k in path[:-1]:
        if not isinstance(d.get(k), dict):
            d[k] = {}
        d = d[k]
    d[path[-1]] = value


def _del(d: dict, path: Path_) -> None:
    parent = _get(d, path[:-1]) if len(path) > 1 else d
    if isinstance(parent, dict):
        parent.pop(path[-1], None)


# --- result cells: config.json's `identity` (eval/runner.py writes it) ----------------------------
CELL = RecordKind(
    "result cell",
    locations={("method_config", "checkpoint"): ("method_config", "checkpoint_sha256"),
               ("method_config", "dataset", "path"): ("method_config", "dataset", "sha256"),
               ("eval", "method_kwargs", "checkpoint"): ("method_config", "checkpoint_sha256")},
    added=(Added(("method_config", "revision"), FIRST_REVISION, "method revisions (benchmark 0.2)"),),
)
# the parts of a cell's identity each reader compares (a resume compares all of it)
CELL_STALE = ("task_config", "method_config", "benchmark_version")  # another experiment than would run now
CELL_STALE_REPORTED = ("method_config", "benchmark_version")  # the report's: a `--set` is its own row, not stale
CELL_SAME_METHOD = ("method_config",)  # adoption, and a test cell re-run with its own method
CELL_SAME_WORLD = ("task_config", "catalog_version", "catalog_digest", "benchmark_version")  # adoption's re-run


@dataclass(frozen=True)
class BehaviourChange:
    """A change of a method's behaviour that none of its settings shows (a fixed bug, a new rule), on
    the tasks it touched ("*": all). A method declares its changes (`behaviour_changes`); its revision
    on a task is FIRST_REVISION plus the changes that touched it, so cells stored before read as stale."""
    what: str
    tasks: tuple[str, ...] = ("*",)


def revision_from(changes: tuple[BehaviourChange, ...], task: str) -> int:
    """A method's revision on `task`: FIRST_REVISION plus its declared changes that touched it."""
    return FIRST_REVISION + sum(1 for c in changes if "*" in c.tasks or task in c.tasks)


def revision_of(method_config: dict | None) -> int:
    """The revision a stored method config was made at (FIRST_REVISION where it has none)."""
    return CELL.read({"method_config": method_config or {}})["method_config"]["revision"]


# --- datasets: generate-config.json / data.h5 attrs["config"] (workflows/generate.py) -------------
# The hybrid sampler's settings added after datasets were published: left out at their default, so
# a published set's identity (and its bytes) stay as they were. The data sampler `hybrid` stores the
# same settings under the same names (methods/hybrid.py) and reads them through SAMPLER_SETTINGS.
_SAMPLER_ADDED = (Added(("side_weight",), 0.0, "after dataset 3.0.0"),
                  Added(("random_max_tilt",), 30.0, "after dataset 3.1.0"),  # methods.random.DEFAULT_MAX_TILT
                  Added(("face_weight",), 0.0, "after dataset 3.2.0"),
                  Added(("face_top_band",), 0.0, "after dataset 4.0.0"))
DATASET = RecordKind("dataset", added=_SAMPLER_ADDED, omit_at_default=True)
SAMPLER_SETTINGS = RecordKind("hybrid sampler settings", added=_SAMPLER_ADDED, omit_at_default=True)

# --- checkpoints: the stored model config (models/checkpoint.py loads through these) --------------
A3D_MODEL = RecordKind("A3D checkpoint model config", added=(
    Added(("displacement",), "raw_m", "dataset schema 1.2"),
    Added(("kl_free_bits",), 0.0, "dataset schema 1.2", unless=("displacement",)),
    Added(("motion_field_dim",), 0, "the motion field"),
    Added(("frame",), "world", "the operation frame (issue 37)"),
    Added(("op_relative",), False, "the operation frame (issue 37)"),
))
DP3_MODEL = RecordKind("DP3 checkpoint model config", added=(
    Added(("frame",), "world", "the operation frame (issue 37)"),
    Added(("grasp_state",), False, "the operation frame (issue 37)"),
))

RECORD_KINDS = (CELL, DATASET, SAMPLER_SETTINGS, A3D_MODEL, DP3_MODEL)
