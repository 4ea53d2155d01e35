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

Cache: numba keys a cached kernel on its own source file only, so a kernel whose callee in
another file changed would load stale machine code.  The cache directory is therefore named
after a hash of every source file of this package (and the numba version): any change to the
core compiles everything afresh, once.  It lives in the package's ``__pycache__`` when that is
writable, else in ``~/.cache/rotor_sim_ros``; ``NUMBA_CACHE_DIR`` overrides it.
"""

from __future__ import annotations

import hashlib
import os
import shutil
from pathlib import Path

import numba

_CORE = Path(__file__).resolve().parent


def _cache_dir() -> str:
    """Return a writable cache directory named after the core's sources (``''``: none)."""
    digest = hashlib.sha256(numba.__version__.encode())
    for path in sorted(_CORE.glob("*.py")):
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    tag = f"numba-{digest.hexdigest()[:16]}"
    for base in (_CORE / "__pycache__", Path.home() / ".cache" / "rotor_sim_ros"):
        try:
            (base / tag).mkdir(parents=True, exist_ok=True)
            probe = base / tag / ".writable"
            probe.touch()
        except OSError:
            continue
        for old in base.glob("numba-*"):  # caches of earlier sources
            if old.name != tag:
                shutil.rmtree(old, ignore_errors=True)
        return str(base / tag)
    return ""


if not os.environ.get("NUMBA_CACHE_DIR"):
    numba.config.CACHE_DIR = _cache_dir()

njit = numba.njit(cache=True, nogil=True, fastmath={"contract", "reassoc", "nsz"})
