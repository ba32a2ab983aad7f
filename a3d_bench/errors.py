"""The one error type for a configuration value that a3d-bench does not accept (a task, model,
training or device setting). Its message names the bad value and the accepted ones; the CLI turns
it into a usage error. Errors about files (datasets, checkpoints, results folders) have their own
types beside the code that reads those files."""
from __future__ import annotations


class ConfigError(ValueError):
    """A configuration value outside what a3d-bench accepts; the message says which and what is accepted."""


def reject_unknown_keys(d: dict, known, what: str, error: type[ConfigError] = ConfigError) -> None:
    """Raise `error` naming the keys of `d` that are not in `known` (a config's field names) and the
    valid ones: the one check every config's `from_dict` makes before construction."""
    unknown = sorted(set(d) - set(known))
    if unknown:
        raise error(f"unknown {what} {unknown}; valid: {sorted(known)}")
