"""Compilation switch for the array kernels.

Every kernel is plain Python/numpy written so that numba can compile it; ``njit`` compiles it
with an on-disk cache (``cache=True``) and releases the GIL (``nogil=True``) so a ROS executor
keeps running while the integrator works.  The uncompiled function stays available as
``kernel.py_func`` and is what the tests compare the compiled code against.

Floating-point flags: :data:`FASTMATH`.  Results are bit-for-bit deterministic for a given
machine and numba/LLVM build: the same run gives the same numbers in every process, chunked or
not, from a fresh compilation or from the cache; they agree with the uncompiled Python to
rounding.  Machines with other CPU features (or other numba/LLVM versions) compile other code
and agree to rounding, not bit for bit.

Cache: numba keys a cached kernel on its own source file only, so a kernel whose callee in
another file changed would load stale machine code.  The cache directory is therefore named
after a hash of every source file of this package's core (and the numba version): any change
to the core compiles everything afresh, once.  It lives in ``$XDG_CACHE_HOME/rotor_sim_ros``
(``~/.cache/rotor_sim_ros``) when that is writable, else in the package's ``__pycache__``;
``NUMBA_CACHE_DIR`` overrides it.  Inside it the kernels' cache files are named after their
module, not the path the package is installed at (:class:`PackageCacheLocator`), so every
install of the same sources (a checkout, its colcon build, a copy) shares one compilation.
The :data:`KEEP_CACHES` most recently used source versions are kept.
"""

from __future__ import annotations

import hashlib
import os
import shutil
from pathlib import Path

import numba
from numba.core.caching import UserProvidedCacheLocator

_CORE = Path(__file__).resolve().parent
KEEP_CACHES = 16
"""Cache directories (source versions, about 9 MB each) kept; older ones are removed, so several
checkouts of different versions on one machine do not evict each other."""

FASTMATH = frozenset({"contract", "nsz"})
"""LLVM fast-math flags of every kernel: fused multiply-add (``contract``) and no signed zeros
(``nsz``).  Not ``reassoc``: it lets LLVM reorder sums differently when it compiles a kernel
together with its callees (a fresh compilation) than when it loads their cached machine code,
so fresh and cached results differed in the last bits on some CPUs; without it they are
identical, at a cost in speed measured in ``docs/performance.md``.  Not ``nnan``/``ninf``
either, so the finiteness checks of the integrators keep working, and no approximate
reciprocals."""


def _cache_base() -> list[Path]:
    """Candidate cache folders, preferred first: the user's cache, then the package's."""
    xdg = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return [Path(xdg) / "rotor_sim_ros", _CORE / "__pycache__"]


def _cache_dir() -> str:
    """Return a writable cache directory named after the core's sources (``''``: none)."""
    digest = hashlib.sha256(numba.__version__.encode())
    for path in sorted(_CORE.glob("*.py")):
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    tag = f"numba-{digest.hexdigest()[:16]}"
    for base in _cache_base():
        try:
            (base / tag).mkdir(parents=True, exist_ok=True)
            probe = base / tag / ".writable"
            probe.touch()
        except OSError:
            continue
        others = sorted((p for p in base.glob("numba-*") if p.name != tag),
                        key=lambda p: (p / ".writable").stat().st_mtime
                        if (p / ".writable").exists() else 0.0, reverse=True)
        for old in others[KEEP_CACHES - 1:]:  # caches of older sources
            shutil.rmtree(old, ignore_errors=True)
        return str(base / tag)
    return ""


class PackageCacheLocator(UserProvidedCacheLocator):
    """numba cache locator for this package's kernels: cache files named by module folder.

    numba's own locator names the cache folder after the absolute path of the source file,
    so a colcon build or a copy of the package would compile every kernel again although the
    cache directory is already keyed on the sources.  Other functions fall through to numba's
    locators.
    """

    @classmethod
    def get_suitable_cache_subpath(cls, py_file: str) -> str:
        """Return the cache subfolder of a source file: its folder's name (``core``)."""
        return Path(py_file).parent.name

    @classmethod
    def from_function(cls, py_func, py_file: str):
        """Return a locator for a kernel of this package's core, else ``None``."""
        if Path(py_file).resolve().parent != _CORE:
            return None
        return super().from_function(py_func, py_file)


if not os.environ.get("NUMBA_CACHE_DIR"):
    numba.config.CACHE_DIR = _cache_dir()
if numba.config.CACHE_DIR and not numba.config.CACHE_LOCATOR_CLASSES:
    # numba reads this when a kernel is decorated: ours first, then its own, in its order
    numba.config.CACHE_LOCATOR_CLASSES = ",".join((
        f"{__name__}.PackageCacheLocator", "UserProvidedCacheLocator", "InTreeCacheLocator",
        "UserWideCacheLocator", "IPythonCacheLocator", "ZipCacheLocator"))

njit = numba.njit(cache=True, nogil=True, fastmath=set(FASTMATH))
