"""A small least-recently-used memo for the gas-path kernels, keyed on the exact bytes of the inputs.

A network's finite-difference Jacobian re-evaluates an element once per colour that perturbs one of
its unknowns; many of those columns leave the inputs of an expensive thermodynamic step untouched
(a nozzle's sonic state when only Pt moves, a compressor's isentropic temperature when only a
pressure or the flow moves). Memoising the step on the exact bytes of its inputs returns the very
numbers a fresh evaluation would compute (the kernels are deterministic), so results are unchanged.
The least recently used entry goes first, so the base point of a Jacobian stays while its columns
come and go.
"""

from __future__ import annotations

from collections import OrderedDict

import numpy as np


def key_of(x):
    """Hashable exact key of a float or array (bytes and shape)."""
    if isinstance(x, float):
        return x
    x = np.asarray(x)
    return (x.tobytes(), x.shape) if x.ndim else float(x)


class Memo:
    """get(key) -> value or None; put(key, value); at most `size` entries (LRU)."""

    def __init__(self, size: int = 64):
        self.size = size
        self.entries: OrderedDict = OrderedDict()

    def get(self, key):
        value = self.entries.get(key)
        if value is not None:
            self.entries.move_to_end(key)
        return value

    def put(self, key, value):
        self.entries[key] = value
        if len(self.entries) > self.size:
            self.entries.popitem(last=False)
        return value

    def clear(self):
        self.entries.clear()
