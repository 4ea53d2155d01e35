"""Where the shipped model and scenario files live, and how names resolve to files.

The configuration directory ``<config>`` holds ``models/*.yaml`` and ``scenarios/*.yaml``.  It is
the first of

1. the installed ROS share, ``get_package_share_directory('rotor_sim_ros')/config``, when
   ``ament_index_python`` imports and finds the package (needs ``AMENT_PREFIX_PATH``);
2. ``sys.prefix/share/rotor_sim_ros/config`` when it exists (``pip install .`` into a venv);
3. the source tree's ``config/`` next to the package directory (editable installs, checkouts).

No ROS runtime is needed.
"""

from __future__ import annotations

import sys
from pathlib import Path

PACKAGE = "rotor_sim_ros"
_SOURCE_CONFIG = Path(__file__).resolve().parent.parent / "config"


def ament_share(package: str) -> Path | None:
    """Return a package's share directory from the ament index, or ``None`` if unavailable.

    Needs ``ament_index_python`` and the package on ``AMENT_PREFIX_PATH``.
    """
    try:
        from ament_index_python.packages import get_package_share_directory
    except ImportError:
        return None
    try:
        return Path(get_package_share_directory(package))
    except (LookupError, OSError, ValueError):
        return None


def _ament_config() -> Path | None:
    """Return the ``config`` directory of the ament share, or ``None`` if unavailable."""
    share = ament_share(PACKAGE)
    config = share / "config" if share is not None else None
    return config if config is not None and config.is_dir() else None


def config_dir() -> Path:
    """Return the directory of the shipped configuration (``models/``, ``scenarios/``).

    Returns
    -------
    Path
        The installed share's ``config`` (ament index, then ``sys.prefix``) or, failing both,
        the source tree's ``config``.

    """
    ament = _ament_config()
    if ament is not None:
        return ament
    prefix = Path(sys.prefix) / "share" / PACKAGE / "config"
    if prefix.is_dir():
        return prefix
    return _SOURCE_CONFIG


def available(kind: str) -> list[str]:
    """List the names (file stems) of the shipped ``models`` or ``scenarios``.

    Parameters
    ----------
    kind : {"models", "scenarios"}
        Subdirectory of :func:`config_dir`.

    Returns
    -------
    list of str
        Sorted names, without ``.yaml``; empty if the directory does not exist.

    """
    if kind not in ("models", "scenarios"):
        raise ValueError(f"kind {kind!r}: allowed 'models', 'scenarios'")
    directory = config_dir() / kind
    return sorted(p.stem for p in directory.glob("*.yaml")) if directory.is_dir() else []


def _resolve(name_or_path: str | Path, kind: str) -> Path:
    """Resolve an existing file path or a bare name in ``<config>/<kind>/``."""
    given = Path(name_or_path).expanduser()
    if given.is_file():
        return given.resolve()
    directory = config_dir() / kind
    text = str(name_or_path)
    if given.name == text and text not in ("", ".", ".."):
        stem = text[:-5] if text.endswith(".yaml") else text
        candidate = directory / f"{stem}.yaml"
        if candidate.is_file():
            return candidate.resolve()
    names = available(kind)
    listing = ", ".join(names) if names else "none"
    singular = kind[:-1]
    raise FileNotFoundError(
        f"{singular} {text!r} not found: it is not an existing file (relative to {Path.cwd()}) "
        f"and not a {singular} name in {directory} (available: {listing})")


def resolve_model(name_or_path: str | Path) -> Path:
    """Return the absolute path of a model file.

    Parameters
    ----------
    name_or_path : str or Path
        An existing file (absolute, or relative to the working directory), or the bare name of
        a shipped model (``"jeffcott"`` or ``"jeffcott.yaml"``) in ``<config>/models/``.

    Returns
    -------
    Path
        The resolved absolute path.

    Raises
    ------
    FileNotFoundError
        If neither exists; the message lists the available model names.

    """
    return _resolve(name_or_path, "models")


def resolve_scenario(name_or_path: str | Path) -> Path:
    """Return the absolute path of a scenario file (as :func:`resolve_model`, in ``scenarios/``).

    Parameters
    ----------
    name_or_path : str or Path
        An existing file, or the bare name of a shipped scenario (with or without ``.yaml``).

    Returns
    -------
    Path
        The resolved absolute path.

    Raises
    ------
    FileNotFoundError
        If neither exists; the message lists the available scenario names.

    """
    return _resolve(name_or_path, "scenarios")
