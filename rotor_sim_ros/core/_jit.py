"""Compilation switch for the array kernels.

Every kernel is plain Python/numpy written so that numba can compile it; ``njit`` compiles it
with an on-disk cache (``cache=True``) and releases the GIL (``nogil=True``) so a ROS executor
keeps running while the integrator works.  The uncompiled function stays available as
``kernel.py_func`` and is what the tests compare the compiled code against.
"""

from __future__ import annotations

import numba

njit = numba.njit(cache=True, nogil=True, fastmath=False)
