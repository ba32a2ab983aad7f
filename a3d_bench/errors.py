"""The one error type for a configuration value that a3d-bench does not accept (a task, model,
training or device setting). Its message names the bad value and the accepted ones; the CLI turns
it into a usage error. Errors about files (datasets, checkpoints, results folders) have their own
types beside the code that reads those files."""
from __future__ import annotations


class ConfigError(ValueError):
    """A configuration value outside what a3d-bench accepts; the message says which and what is accepted."""
