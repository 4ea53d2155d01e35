"""What ``rotor-sim`` and its subcommands share: exit codes, :class:`UsageError`, run defaults.

Only the standard library and :mod:`~rotor_sim_ros.core.run_config` are imported, so that the
parser (``rotor-sim --help``) can name the defaults without loading the physics core or rclpy.
"""

from __future__ import annotations

from ..core import run_config

EXIT_OK = 0
EXIT_USAGE = 2
EXIT_FAILURE = 3
EXIT_INTERRUPTED = 130
EXIT_SIGNAL_BASE = 128
"""A run stopped by signal ``n`` exits with ``128 + n`` (130 SIGINT, 143 SIGTERM)."""

DEFAULT_SAMPLE_RATE = run_config.default("sample_rate")
DEFAULT_CHUNK_DURATION = run_config.default("chunk_duration")
DEFAULT_DURATION = 1.0


class UsageError(Exception):
    """A problem with the arguments, the model or scenario, or the files: exit code 2."""
