"""The goal-conditioned side of praxis's envs (gymnasium-robotics' ``GoalEnv``): Dict
observations of ``observation``, ``achieved_goal`` and ``desired_goal`` (``float32`` by
default, as panda-gym's; ``float64`` on request), and rewards, terminations and truncations as functions of goal pairs,
vectorised over leading dimensions (what Stable-Baselines3's ``HerReplayBuffer`` calls).
"""

from __future__ import annotations

from typing import Any, Optional, Sequence

import numpy as np
from gymnasium import spaces

Layout = Sequence[tuple[str, int, int]]


def dict_space(layout: Layout, low: np.ndarray, high: np.ndarray, dtype: Any = np.float32) -> spaces.Dict:
    """The Dict space (of ``dtype`` boxes) of a flat observation's parts."""
    return spaces.Dict(
        {key: spaces.Box(low[a:b].astype(dtype), high[a:b].astype(dtype), dtype=dtype) for key, a, b in layout}
    )


def split(
    layout: Layout, flat: np.ndarray, out: Optional[dict[str, np.ndarray]] = None, dtype: Any = np.float32
) -> dict[str, np.ndarray]:
    """A flat observation (or a batch of them, one per row) as a dict of ``dtype`` arrays
    (copies); into ``out``'s arrays where given."""
    if out is None:
        return {key: flat[..., a:b].astype(dtype) for key, a, b in layout}
    for key, a, b in layout:
        np.copyto(out[key], flat[..., a:b], casting="same_kind")
    return out


def goal_call(native: Any, method: str, achieved_goal: Any, desired_goal: Any, dtype: Any) -> np.ndarray:
    """``native.<method>`` over goal pairs of any leading shape: ``(3,)`` gives a 0-d array,
    ``(n, 3)`` an ``(n,)`` array, as panda-gym's ``compute_reward``."""
    a = np.asarray(achieved_goal, dtype=np.float64)
    d = np.asarray(desired_goal, dtype=np.float64)
    if a.shape != d.shape or a.ndim == 0:
        raise ValueError(f"achieved_goal {a.shape} and desired_goal {d.shape} must have the same shape (…, goal)")
    lead = a.shape[:-1]
    rows = int(np.prod(lead)) if lead else 1
    out = getattr(native, method)(
        np.ascontiguousarray(a.reshape(rows, a.shape[-1])),
        np.ascontiguousarray(d.reshape(rows, d.shape[-1])),
    )
    return np.asarray(out, dtype=dtype).reshape(lead)
