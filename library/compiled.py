"""What the library's compiled (numba) kernels share: their compile options, and the argument vectors
their one signature takes (docs/architecture.md, "Why numba").

numba types an array by dtype, layout and writeability, so a read-only input (a memoised result) next
to a writeable one would compile a second signature at its first sight, inside a run's timing; every
kernel therefore takes writeable contiguous float64 vectors (kernel_vector).
"""

from __future__ import annotations

import numpy as np

# numpy's inf/nan on a division by zero (not ZeroDivisionError); no fastmath (IEEE arithmetic, no
# reassociation); machine code cached next to each module
JIT = {"cache": True, "error_model": "numpy"}


def kernel_vector(x, n: int | None = None) -> np.ndarray:
    """x as a writeable contiguous float64 vector (x itself when it is one): of its own size, or of n
    entries (one value repeated for a scalar)."""
    x = np.asarray(x, dtype=float)
    if n is None or x.size == n:
        if x.ndim == 1 and x.flags.c_contiguous and x.flags.writeable:
            return x
        return np.array(x, dtype=float).reshape(-1)  # a copy: contiguous and writeable
    if x.size != 1:
        raise ValueError(f"{x.size} values for {n} points")
    return np.full(n, x.reshape(-1)[0])
