"""Constants shared by the env wrappers."""

from __future__ import annotations

#: Seeds drawn for a first unseeded reset lie below this (the native envs take u64 seeds).
SEED_LIMIT = 2**63 - 1
