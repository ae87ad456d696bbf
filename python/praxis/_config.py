"""Keyword arguments as the ``key=value`` pairs praxis's env configs read."""

from __future__ import annotations

import numbers
from typing import Any, Mapping


#: Seeds drawn for a first unseeded reset lie below this (the native envs take u64 seeds).
SEED_LIMIT = 2**63 - 1


def _text(key: str, value: Any) -> str:
    if isinstance(value, (bool,)) or type(value).__name__ == "bool_":
        return "true" if bool(value) else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))
    if isinstance(value, str):
        return value
    if isinstance(value, (list, tuple)) or type(value).__name__ == "ndarray":
        return ",".join(_text(key, v) for v in list(value))
    raise ValueError(
        f"config {key}={value!r}: expected a number, a boolean, a string or a list of them, "
        f"got {type(value).__name__}"
    )


def config_pairs(config: Mapping[str, Any]) -> list[tuple[str, str]]:
    """``{"dof": ["SHOULDER", "ELBOW"], "timestep": 0.02}`` → ``[("dof", "SHOULDER,ELBOW"), ("timestep", "0.02")]``."""
    return [(str(k), _text(str(k), v)) for k, v in config.items()]
