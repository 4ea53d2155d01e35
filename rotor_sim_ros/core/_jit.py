"""Compilation switch for the array kernels.

Every kernel is plain Python/numpy written so that numba can compile it; ``njit`` compiles it
with an on-disk cache (``cache=True``) and releases the GIL (``nogil=True``) so a ROS executor
keeps running while the integrator works.  The uncompiled function stays available as
``kernel.py_func`` and is what the tests compare the compiled code against.

Floating-point flags: ``contract`` (fused multiply-add), ``reassoc`` (vectorised sums and dot
products) and ``nsz``; not ``nnan``/``ninf``, so the finiteness checks of the integrators keep
working, and not approximate reciprocals.  Results are deterministic for a given machine and
build (chunked = unchunked, cached = fresh compilation) and agree with the uncompiled Python to
rounding.
"""

from __future__ import annotations

import numba

njit = numba.njit(cache=True, nogil=True, fastmath={"contract", "reassoc", "nsz"})
