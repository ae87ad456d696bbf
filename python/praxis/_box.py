"""A Box action space whose ``sample()`` skips Gymnasium's general path where it can."""

from __future__ import annotations

import numpy as np
from gymnasium import spaces


class BoundedBox(spaces.Box):
    """Gymnasium's ``Box``, with a fast ``sample()`` when every coordinate is bounded on
    both sides and the dtype is a float: one ``uniform`` draw from ``np_random``, the very
    draw (and values) of ``Box.sample`` for such a box — about a tenth of its time, which a
    random-action loop or an off-policy learner's warm-up pays every step. Any other box
    samples as ``Box`` does."""

    def sample(self, mask=None, probability=None):
        """A sample of the box (see ``gymnasium.spaces.Box.sample``)."""
        if mask is not None or probability is not None or not self._fast:
            return super().sample(mask=mask, probability=probability)
        # numpy's uniform is low + (high − low)·u with u its next double: the same
        # arithmetic here, so the same values and the same stream.
        u = self.np_random.random(self._size)
        return (self._flat_low + self._range * u).reshape(self.shape).astype(self.dtype, copy=False)

    @property
    def _fast(self) -> bool:
        fast = self.__dict__.get("_fast_cache")
        if fast is None:
            fast = bool(self.dtype.kind == "f" and np.all(self.bounded_below & self.bounded_above))
            self.__dict__["_fast_cache"] = fast
            low = self.low.reshape(-1).astype(np.float64)
            self.__dict__["_flat_low"] = low
            self.__dict__["_range"] = self.high.reshape(-1).astype(np.float64) - low
            self.__dict__["_size"] = low.size
        return fast
