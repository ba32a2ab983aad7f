"""docs/protocol.md's parameter table is the code's (tasks/parameter_table.py): a change of a
default that the document does not follow fails here."""
from __future__ import annotations

from pathlib import Path

from a3d_bench.tasks.parameter_table import block_in, document_block

DOC = Path(__file__).resolve().parents[2] / "docs" / "protocol.md"


def test_the_protocol_documents_the_codes_parameters():
    stored = block_in(DOC.read_text())
    assert stored is not None, "docs/protocol.md lost its generated parameter block"
    assert stored == document_block(), ("docs/protocol.md's parameter table differs from the code: paste "
                                        "`a3d-bench tasks --parameters` between its markers")


def test_the_table_follows_a_changed_default(monkeypatch):
    from dataclasses import replace

    from a3d_bench.tasks import defaults

    before = document_block()
    changed = {**defaults.TASK_DEFAULTS}
    changed["screw"] = replace(changed["screw"], config=changed["screw"].config.with_(support_preload=10.0))
    monkeypatch.setattr(defaults, "TASK_DEFAULTS", changed)
    from a3d_bench.tasks import parameter_table

    monkeypatch.setattr(parameter_table, "TASK_DEFAULTS", changed)
    after = document_block()
    assert after != before and "| 10 | 8 | 8 | 2 | N |" in after
