"""The one set-up of a worker process, local or Ray: one core's worth of torch threads (torch's
default pool would oversubscribe a machine whose cores the workers already share) and, for the
local pools, an end together with the driver (parent_watch.die_with_parent), so that a killed run
leaves no orphans and resumes from what its workers stored."""
from __future__ import annotations

from .parent_watch import die_with_parent


def init_worker(torch_threads: int = 1, with_parent: bool = True) -> None:
    """Set up this worker process: end with its parent (`with_parent`; Ray manages its own
    actors) and run torch on `torch_threads` threads."""
    if with_parent:
        die_with_parent()
    import torch

    torch.set_num_threads(torch_threads)
