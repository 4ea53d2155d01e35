"""Process entry point shared by the node executables: init, spin, clean shutdown.

A node that cannot start because of its configuration (a parameter outside its range, a bad
model or scenario file) raises :class:`ConfigurationError`; the executable then logs the reason
and exits with status 1 instead of printing a traceback.
"""

from __future__ import annotations

from collections.abc import Callable

import rclpy
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.exceptions import (
    InvalidParameterTypeException,
    InvalidParameterValueException,
    ParameterException,
)
from rclpy.executors import Executor, ExternalShutdownException
from rclpy.node import Node


class ConfigurationError(Exception):
    """A model, scenario or parameter value that prevents a node from starting."""


def declare(node: Node, name: str, default: object, descriptor: ParameterDescriptor,
            ignore_override: bool = False) -> None:
    """Declare a parameter; a value outside its descriptor raises :class:`ConfigurationError`."""
    try:
        node.declare_parameter(name, default, descriptor, ignore_override)
    except (InvalidParameterValueException, InvalidParameterTypeException,
            ParameterException) as exc:
        raise ConfigurationError(f"parameter {name}: {exc}") from None


def float_range(lo: float, hi: float) -> list[FloatingPointRange]:
    """Return a descriptor's ``floating_point_range``: ``lo ≤ value ≤ hi``, any step."""
    return [FloatingPointRange(from_value=lo, to_value=hi, step=0.0)]


def int_range(lo: int, hi: int) -> list[IntegerRange]:
    """Return a descriptor's ``integer_range``: ``lo ≤ value ≤ hi``."""
    return [IntegerRange(from_value=lo, to_value=hi, step=1)]


def run_node(make_node: Callable[[], Node], name: str, args: list[str] | None = None,
             executor: Callable[[], Executor] | None = None) -> None:
    """Create the node and spin it until Ctrl-C or shutdown.

    ``name`` is the logger used when the node cannot start; ``executor`` makes the executor to
    spin with (rclpy's default single-threaded one when ``None``).  Exits with status 1 after
    logging a :class:`ConfigurationError`.
    """
    rclpy.init(args=args)
    node = None
    status = 0
    try:
        node = make_node()
        rclpy.spin(node, executor=None if executor is None else executor())
    except ConfigurationError as exc:
        rclpy.logging.get_logger(name).error(f"cannot start: {exc}")
        status = 1
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    if status:
        raise SystemExit(status)
