"""ManiSkill3 environments of a3d-bench, registered with `@register_env` on import."""
from . import part_drop  # noqa: F401
