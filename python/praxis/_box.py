"""A Box action space whose ``sample()`` skips Gymnasium's general path where it can."""

from __future__ import annotations

import numpy as np
from gymnasium import spaces


class BoundedBox(spaces.Box):
    """Gymnasium's ``Box``, with a fast ``sample()`` when every coordinate is bounded on
    both sides and the dtype is a float: ``low + (high − low)·u`` from one ``random()``
    call of ``np_random``, the very arithmetic (and values) of ``Box.sample``'s ``uniform``
    draw for such a box, at a fraction of its time — which a random-action loop or an
    off-policy learner's warm-up pays every step. Any other box samples as ``Box`` does."""

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self._fast = bool(self.dtype.kind == "f" and np.all(self.bounded_below & self.bounded_above))
        self._flat_low = self.low.reshape(-1).astype(np.float64)
        self._range = self.high.reshape(-1).astype(np.float64) - self._flat_low

    def sample(self, mask=None, probability=None):
        """A sample of the box (see ``gymnasium.spaces.Box.sample``)."""
        if mask is not None or probability is not None or not self._fast:
            return super().sample(mask=mask, probability=probability)
        u = self.np_random.random(self._flat_low.size)
        return (self._flat_low + self._range * u).reshape(self.shape).astype(self.dtype, copy=False)
