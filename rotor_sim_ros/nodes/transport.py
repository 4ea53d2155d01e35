"""The Fast DDS transport profile shipped with the package (``docs/topics.md``, "Transport").

One chunk of every data topic is about 600 KB at the defaults (``pads`` alone 410 KB), more
than Fast DDS's default 512 KB shared-memory segment; with it, chunks arrive up to seconds
late. ``fastdds_profile.xml`` (package data, next to this module) keeps Fast DDS's builtin
transports, shared memory on this host and UDPv4 to other hosts, with a larger segment.

Every node executable calls :func:`use_package_transport_profile` (in ``entry.run_node``,
before ``rclpy.init``), so
``ros2 run`` needs no extra file. The user's own Fast DDS configuration always wins: the
profile is not applied when a profile file variable or ``FASTDDS_BUILTIN_TRANSPORTS`` is set
(even empty), or when the working directory holds a default profile file that Fast DDS loads
by itself.
"""

from __future__ import annotations

import os
from collections.abc import MutableMapping
from pathlib import Path

PROFILE = Path(__file__).with_name("fastdds_profile.xml")
PROFILE_VARIABLES = ("FASTRTPS_DEFAULT_PROFILES_FILE", "FASTDDS_DEFAULT_PROFILES_FILE")
"""Fast DDS 2 (ROS 2 Jazzy) reads the first, Fast DDS 3 the second."""
USER_SETTINGS = (*PROFILE_VARIABLES, "FASTDDS_BUILTIN_TRANSPORTS")
DEFAULT_PROFILE_FILES = ("DEFAULT_FASTRTPS_PROFILES.xml", "DEFAULT_FASTDDS_PROFILES.xml")
"""Files Fast DDS loads from the working directory when they exist."""


def use_package_transport_profile(environ: MutableMapping[str, str] = os.environ,
                                  cwd: Path | None = None) -> Path | None:
    """Point Fast DDS at :data:`PROFILE` unless the user configured Fast DDS.

    Sets both :data:`PROFILE_VARIABLES` in ``environ`` (this process's environment, inherited
    by its children) and returns the profile's path; returns ``None`` and changes nothing when
    any of :data:`USER_SETTINGS` is set or ``cwd`` (default: the working directory) holds one
    of :data:`DEFAULT_PROFILE_FILES`. Call it before ``rclpy.init``.
    """
    here = Path.cwd() if cwd is None else cwd
    if any(name in environ for name in USER_SETTINGS) or any(
            (here / name).is_file() for name in DEFAULT_PROFILE_FILES):
        return None
    for name in PROFILE_VARIABLES:
        environ[name] = str(PROFILE)
    return PROFILE
