"""What every checkpoint-backed support method (A3D and its ablations, DP3) shares: where its
checkpoint of a task lies (`checkpoint_dir / PREFIX-TASK.pt`, or `--method-arg checkpoint=PATH`
with `{task}` in PATH standing for the task, so that one argument names a checkpoint per task),
loading it once in `bind` with an error naming what is shipped and how to train one, binding on
first use or on another task, the episode's random generator seeded from (seed, episode seed),
the provenance its config reports (the file and its sha256), and the height the base is shown to
the model at (`scale_to`; docs/design.md, "Push and pull bases are shown at the training drawers'
height")."""
from __future__ import annotations

from pathlib import Path

import torch

from ..digest import sha256_file
from ..seeds import method_episode_seed
from .base import SupportMethod
from ..repo_paths import assets_root, shown_path

CHECKPOINT_DIR = assets_root() / "checkpoints"  # the checkout's assets/checkpoints, or the installed wheel's
# `scale_to`'s accepted heights, m (0: as observed). The catalog's bases are 0.12-0.60 m tall; a
# shown height beyond 2 m is a typo (centimetres for metres), not an experiment.
SCALE_TO_RANGE = (0.0, 2.0)


class CheckpointedMethod(SupportMethod):
    """A method whose weights are one checkpoint per task; a subclass sets `checkpoint_prefix`,
    `label` and `train_command` and implements `load(path, task) -> (model, meta)`."""
    role = "learned"

    checkpoint_dir = CHECKPOINT_DIR  # where the shipped checkpoint of each task lies
    checkpoint_prefix = ""  # the shipped file of task T is checkpoint_dir / f"{checkpoint_prefix}-{T}.pt"
    label = ""  # the method's name in messages ("A3D", "DP3")
    train_command = ""  # how to make a checkpoint, for the missing-checkpoint error
    training_base_height: dict[str, float] = {}  # task -> the height (m) bases are shown at by default

    def __init__(self, checkpoint: str | None = None, seed: int = 0, scale_to: float | None = None):
        self.checkpoint = checkpoint
        # the height (m) the base is shown at (models/inputs.py scale_about_height); None: the task's
        # training_base_height (none: as observed); 0: as observed
        self.scale_to = None if scale_to is None else float(scale_to)
        self.seed = int(seed)
        self.model = None
        self.meta: dict = {}
        self.task = None
        self.checkpoint_sha256: str | None = None
        self.generator = torch.Generator().manual_seed(self.seed)

    def load(self, path: Path, task: str):
        """(model, checkpoint metadata) read from `path` for `task`; raises CheckpointError."""
        raise NotImplementedError

    def default_checkpoint(self, task: str) -> Path:
        return self.checkpoint_dir / f"{self.checkpoint_prefix}-{task}.pt"

    def checkpoint_path(self, task: str) -> Path:
        """The file `task`'s weights come from: `checkpoint` with `{task}` replaced by the task (one
        argument for a run over several tasks, e.g. runs/v10/a3d-{task}/model.pt), else the shipped one."""
        return Path(self.checkpoint.replace("{task}", task)) if self.checkpoint else self.default_checkpoint(task)

    def bind(self, task: str) -> None:
        from ..models.checkpoint import CheckpointError

        path = self.checkpoint_path(task)
        if not path.is_file():
            shipped = sorted(p.name for p in self.checkpoint_dir.glob(f"{self.checkpoint_prefix}-*.pt"))
            raise CheckpointError(f"no {self.label} checkpoint for task {task!r} at {path}; shipped: "
                                  f"{', '.join(shipped) or 'none'}; train one with `{self.train_command}` and "
                                  f"pass --method-arg checkpoint=PATH")
        self.model, self.meta = self.load(path, task)
        self.task = task
        self.path = path
        self.checkpoint_sha256 = sha256_file(path)

    def reset(self, episode_seed: int) -> None:
        self.generator = torch.Generator().manual_seed(method_episode_seed(self.seed, episode_seed))

    def bound_to(self, task: str):
        """The model's config, after binding to `task` if this method is not bound to it yet."""
        if self.model is None or self.task != task:
            self.bind(task)
        return self.model.cfg

    def shown_height(self, task: str) -> float:
        """The height (m) the base is shown to the model at on `task`; 0: as observed."""
        return self.training_base_height.get(task, 0.0) if self.scale_to is None else self.scale_to

    def scale_config(self) -> dict:
        """{"scale_to": H} where bases are shown at a height; {} where as observed (the configs
        before it stay as they were)."""
        shown = self.shown_height(self.task) if self.task else (self.scale_to or 0.0)
        return {"scale_to": shown} if shown else {}

    def checkpoint_config(self) -> dict:
        """The file the weights came from and the seed (the first keys of the method's config)."""
        path = getattr(self, "path", self.checkpoint)
        return {"checkpoint": str(path) if path is None else shown_path(path), "seed": self.seed}
