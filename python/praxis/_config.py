"""Constants and settings shared by the env wrappers."""

from __future__ import annotations

from typing import Any, Optional, Sequence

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
