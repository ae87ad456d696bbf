"""Constants, settings and spaces shared by the env wrappers."""

from __future__ import annotations

from typing import Any, Optional, Sequence

import numpy as np
from gymnasium import spaces

from ._box import BoundedBox
from ._goal import dict_space

#: Seeds drawn for a first unseeded reset lie below this (the native envs take u64 seeds).
SEED_LIMIT = 2**63 - 1


def native_settings(env_id: str, modes: Sequence[str], render_mode: Optional[str], config: dict) -> dict[str, Any]:
    """The native env's settings: ``config`` and, where given, ``render_mode``.

    Raises:
        ValueError: ``render_mode`` is not one of ``modes`` (the id's render modes).
    """
    if render_mode is not None and render_mode not in modes:
        raise ValueError(f"{env_id}: render_mode={render_mode!r} is not supported (supported: {list(modes)})")
    settings = dict(config)
    if render_mode is not None:
        settings["render_mode"] = render_mode
    return settings


SCHEDULES = ("adaptive", "parallel", "serial")


def resolve_schedule(schedule: Any) -> str:
    """A vector env's ``schedule`` option: one of :data:`SCHEDULES`; anything else is a
    ``ValueError`` naming it."""
    if not isinstance(schedule, str) or schedule not in SCHEDULES:
        raise ValueError(f"schedule must be one of {', '.join(SCHEDULES)}, got {schedule!r}")
    return schedule


def resolve_threads(threads: Any) -> Optional[int]:
    """A vector env's ``threads`` option: ``None`` (rayon's global pool) or a positive
    integer; anything else is a ``ValueError`` naming it."""
    if threads is None:
        return None
    if isinstance(threads, bool) or not isinstance(threads, (int, np.integer)) or threads < 1:
        raise ValueError(f"threads must be a positive integer or None, got {threads!r}")
    return int(threads)


def resolve_dtype(env_id: str, dtype: Any, goal_conditioned: bool) -> np.dtype:
    """The dtype of an env's spaces, observations and actions: ``float32`` or ``float64``;
    ``None`` picks ``float32`` for the goal-conditioned envs (panda-gym's tasks, as
    panda-gym's spaces) and ``float64`` for the others (the Rust env's own values). The
    physics runs in ``float64`` either way.

    Raises:
        ValueError: any other dtype, named with the env.
    """
    if dtype is None:
        return np.dtype(np.float32 if goal_conditioned else np.float64)
    try:
        resolved = np.dtype(dtype)
    except TypeError as e:
        raise ValueError(f"{env_id}: dtype={dtype!r} is not a dtype (float32 or float64)") from e
    if resolved not in (np.dtype(np.float32), np.dtype(np.float64)):
        raise ValueError(f"{env_id}: dtype={dtype!r} is not supported (float32 or float64)")
    return resolved


def native_spaces(env_id: str, native: Any, dtype: Any) -> tuple[np.dtype, spaces.Space, BoundedBox]:
    """The dtype, the (single-env) observation space and the action space of a native env or
    vector env: a ``Box`` or, for a goal-conditioned env, the ``Dict`` of its goal layout,
    each in the dtype :func:`resolve_dtype` picks; the bounds are cast to it (a ``float32``
    ``Box`` warns of bounds given in ``float64``).

    Raises:
        ValueError: an unsupported dtype, named with the env.
    """
    layout = native.goal_layout
    resolved = resolve_dtype(env_id, dtype, layout is not None)
    low, high = (np.asarray(b).astype(resolved) for b in native.observation_bounds)
    if layout is None:
        observation = spaces.Box(low, high, dtype=resolved)
    else:
        observation = dict_space(layout, low, high, resolved)
    low, high = (np.asarray(b).astype(resolved) for b in native.action_bounds)
    return resolved, observation, BoundedBox(low, high, dtype=resolved)
