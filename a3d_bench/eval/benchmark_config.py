"""The benchmark run's configuration: which cells (method x task x split), how many rounds and
episodes, the workers and backend, a final run's leave; and a cell's state from what its folder
holds. eval/benchmark.py runs it; eval/staleness.py judges its done cells."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from ..methods import list_methods
from ..methods.registry import PAPER_ROWS
from ..parts.catalog import SPLIT_NAMES
from ..errors import ConfigError
from ..tasks.registration import TASKS
from .locked_tier import DEFAULT_LEDGER, LOCKED_SPLIT, refuse_test_tier

NOT_RUN_FILE = "not_run.json"
METHOD_SETS = {"paper": tuple(PAPER_ROWS)}  # --methods paper (default) | all | a comma list


@dataclass(frozen=True)
class Cell:
    method: str
    task: str
    split: str

    @property
    def name(self) -> str:
        return f"{self.task}-{self.split}-{self.method}"


@dataclass(frozen=True)
class BenchmarkConfig:
    out: str = "runs/benchmark"
    methods: tuple[str, ...] = tuple(PAPER_ROWS)
    tasks: tuple[str, ...] = tuple(TASKS)
    splits: tuple[str, ...] = ("train",)
    episodes: int = 100
    rounds: int = 3
    seed: int = 0
    workers: int = 2
    method_kwargs: dict = field(default_factory=dict)  # method -> {arg: value}
    backend: str = "local"  # local: cells on worker processes; ray: each cell's episodes on Ray actors
    address: str | None = None  # ray: an existing cluster (None: start one here)
    final_run: str | None = None  # the final run's id (run_final opens it): the only leave to run the test tier
    ledger: str = str(DEFAULT_LEDGER or "")  # "": none (an installed a3d-bench has no committed ledger)

    def __post_init__(self):
        for name in ("methods", "tasks", "splits"):
            object.__setattr__(self, name, tuple(getattr(self, name)))
        errs = []
        from ..methods.registry import UnknownMethod, resolve

        for m in self.methods:  # registered, entry points and module:Class paths (imported here)
            try:
                resolve(m)
            except UnknownMethod as e:
                errs.append(str(e))
        known = list_methods()
        for kind, values, valid in (("task", self.tasks, tuple(TASKS)), ("split", self.splits, SPLIT_NAMES)):
            bad = [v for v in values if v not in valid]
            if bad or not values:
                errs.append(f"unknown {kind}(s) {bad or 'none given'}; valid: {', '.join(valid)}")
        if not self.methods:
            errs.append(f"unknown method(s) none given; valid: {', '.join(known)}")
        bad = sorted(set(self.method_kwargs) - set(self.methods))
        if bad:
            errs.append(f"method arguments for methods not in the run: {bad}")
        from ..methods.registry import MethodArgumentError, check_method_args

        for m, kw in self.method_kwargs.items():
            if m in known:
                try:
                    check_method_args(m, kw)
                except MethodArgumentError as e:
                    errs.append(str(e))
        if self.backend not in ("local", "ray"):
            errs.append(f"unknown backend {self.backend!r}; valid: local, ray")
        if self.episodes < 1 or self.rounds < 1 or self.workers < 1:
            errs.append(f"episodes, rounds and workers must be >= 1, got {self.episodes}, {self.rounds}, "
                        f"{self.workers}")
        if errs:
            raise ConfigError("invalid benchmark config: " + "; ".join(errs))
        if self.final_run and tuple(self.splits) != (LOCKED_SPLIT,):
            raise ConfigError(f"a final run runs the {LOCKED_SPLIT} tier only (splits {list(self.splits)}): run the "
                              f"other tiers without --final")
        if LOCKED_SPLIT in self.splits and not self.final_run:
            refuse_test_tier(LOCKED_SPLIT, "a benchmark run")

    def cells(self) -> list[Cell]:
        """In the table's order: method rows, train columns before test."""
        return [Cell(m, t, s) for m in self.methods for s in self.splits for t in self.tasks]


def parse_methods(text: str) -> tuple[str, ...]:
    """`paper` (the paper's seven rows), `all` (every registered method) or a comma list."""
    text = text.strip()
    if text == "all":
        return tuple(list_methods())
    if text in METHOD_SETS:
        return METHOD_SETS[text]
    return tuple(m.strip() for m in text.split(",") if m.strip())


def cell_state(cfg: BenchmarkConfig, cell: Cell) -> str:
    """done | not run | partial | todo, from what OUT/CELL holds."""
    d = Path(cfg.out) / cell.name
    if (d / "summary.json").exists():
        return "done"
    if (d / NOT_RUN_FILE).exists():
        return "not run"
    if (d / "episodes").is_dir() and any((d / "episodes").iterdir()):
        return "partial"
    return "todo"
