"""Process entry point shared by the node executables: init, spin, clean shutdown.

A node that cannot start because of its configuration (a parameter outside its range, a bad
model or scenario file) raises :class:`ConfigurationError`; the executable then logs the reason
and exits with status 1 instead of printing a traceback.  Ctrl-C or SIGTERM at any moment,
start-up included, stops the node quietly (status 0); further signals while it shuts down are
noted and otherwise ignored, so the worker finishes its chunk and the process still exits 0
(:mod:`.launcher`).

Parameters: every node is created with ``allow_undeclared_parameters`` so that
:func:`reject_unknown` can refuse a live set of an unknown name with a reason naming it (rclpy's
own refusal does not), and :func:`warn_unknown_overrides` names the start-up values (from a
parameter file or ``-p``) that no declared parameter takes.
"""

from __future__ import annotations

import re
import threading
from collections.abc import Callable, Iterable

import rclpy
from rcl_interfaces.msg import (
    FloatingPointRange,
    IntegerRange,
    ParameterDescriptor,
    SetParametersResult,
)
from rclpy.exceptions import (
    InvalidParameterTypeException,
    InvalidParameterValueException,
    ParameterException,
)
from rclpy.executors import (
    Executor,
    ExternalShutdownException,
    ShutdownException,
    SingleThreadedExecutor,
)
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.signals import SignalHandlerOptions

from ..core import run_config
from .launcher import STOP
from .transport import use_package_transport_profile

NODE_OPTIONS = {"allow_undeclared_parameters": True}
STOP_TIMEOUT = 10.0
"""s the executor is given to finish its callbacks when the node stops."""
"""Keyword arguments of every node's ``Node.__init__`` (see :func:`reject_unknown`)."""


class ConfigurationError(Exception):
    """A model, scenario or parameter value that prevents a node from starting."""


_VALUE = re.compile(r"Invalid parameter value \((.*?)\) for parameter")


def declare(node: Node, name: str, default: object, descriptor: ParameterDescriptor,
            ignore_override: bool = False) -> None:
    """Declare a parameter; a value outside its descriptor raises :class:`ConfigurationError`.

    For a run setting (:data:`~..core.run_config.SETTINGS`) the message is the one
    ``rotor-sim simulate`` gives for the same value.
    """
    try:
        node.declare_parameter(name, default, descriptor, ignore_override)
    except (InvalidParameterValueException, InvalidParameterTypeException,
            ParameterException) as exc:
        setting = run_config.SETTINGS.get(name)
        found = _VALUE.search(str(exc))
        if setting is not None and found and isinstance(exc, InvalidParameterValueException):
            raise ConfigurationError(f"parameter {name} = {found.group(1)}: "
                                     f"{setting.rule()}") from None
        raise ConfigurationError(f"parameter {name}: {exc}") from None


def setting_descriptor(name: str, read_only: bool = True) -> ParameterDescriptor:
    """Return the descriptor of a run setting: its description, unit and range."""
    s = run_config.SETTINGS[name]
    unit = f", {s.unit}" if s.unit else ""
    descriptor = ParameterDescriptor(description=f"{s.description}{unit}", read_only=read_only)
    if isinstance(s.default, int):
        descriptor.integer_range = int_range(int(s.lo), int(s.hi))
    else:
        descriptor.floating_point_range = float_range(s.lo, s.hi)
    return descriptor


def float_range(lo: float, hi: float) -> list[FloatingPointRange]:
    """Return a descriptor's ``floating_point_range``: ``lo ≤ value ≤ hi``, any step."""
    return [FloatingPointRange(from_value=lo, to_value=hi, step=0.0)]


def int_range(lo: int, hi: int) -> list[IntegerRange]:
    """Return a descriptor's ``integer_range``: ``lo ≤ value ≤ hi``."""
    return [IntegerRange(from_value=lo, to_value=hi, step=1)]


def unknown_names(node: Node, names: Iterable[str]) -> list[str]:
    """Return the names among ``names`` that the node has not declared, sorted."""
    return sorted(n for n in set(names) if not node.has_parameter(n))


def reject_unknown(node: Node, params: list[Parameter]) -> SetParametersResult | None:
    """Refuse a parameter update that names an undeclared parameter (``None``: none does)."""
    unknown = unknown_names(node, (p.name for p in params))
    if not unknown:
        return None
    known = ", ".join(sorted(node._parameters))  # noqa: SLF001 (rclpy has no public list)
    return SetParametersResult(successful=False, reason=(
        f"unknown parameter{'s' if len(unknown) > 1 else ''} {', '.join(unknown)}: "
        f"node {node.get_name()} has {known}"))


def warn_unknown_overrides(node: Node) -> list[str]:
    """Log a warning naming start-up values that no declared parameter takes; returns them."""
    overrides = node._parameter_overrides  # noqa: SLF001 (the start-up values, rclpy-private)
    unknown = unknown_names(node, overrides)
    if unknown:
        node.get_logger().warning(
            f"ignoring unknown parameter{'s' if len(unknown) > 1 else ''} "
            f"{', '.join(unknown)} (from the parameter file or -p); this node's parameters: "
            + ", ".join(sorted(node._parameters)))  # noqa: SLF001
    return unknown


def _spin(executor: Executor, failures: list[BaseException]) -> None:
    try:
        executor.spin()
    except (ExternalShutdownException, ShutdownException):
        pass
    except Exception as exc:  # re-raised in the main thread after the clean-up
        failures.append(exc)


def run_node(make_node: Callable[[], Node], name: str, args: list[str] | None = None,
             executor: Callable[[], Executor] | None = None) -> None:
    """Create the node and spin it until Ctrl-C, SIGTERM or shutdown.

    The package's Fast DDS transport profile is used unless the user chose one
    (:mod:`.transport`).  The executor spins on a thread of its own while the main thread
    waits for a stop signal (:data:`~.launcher.STOP`: a flag, never an exception), so the node
    stops within 0.1 s of a Ctrl-C and a second one cannot interrupt the clean-up.  ``name``
    is the logger used when the node cannot start; ``executor`` makes the executor
    (single-threaded when ``None``).  Exits with status 1 after logging a
    :class:`ConfigurationError`.
    """
    use_package_transport_profile()
    stop = STOP.install(name)
    node = spinning = thread = None
    failures: list[BaseException] = []
    status = 0
    try:
        rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
        if not stop.requested:
            node = make_node()
            spinning = executor() if executor is not None else SingleThreadedExecutor()
            spinning.add_node(node)
            thread = threading.Thread(target=_spin, args=(spinning, failures),
                                      name=f"{name}-executor", daemon=True)
            thread.start()
            while thread.is_alive() and not stop.wait(0.1):
                pass
    except ConfigurationError as exc:
        rclpy.logging.get_logger(name).error(f"cannot start: {exc}")
        status = 1
    finally:
        stop.set()  # from here on signals are only noted
        if spinning is not None:
            spinning.shutdown(timeout_sec=STOP_TIMEOUT)
        if thread is not None:  # its wait set holds the node's entities: out before destroying
            thread.join(timeout=STOP_TIMEOUT)
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
        stop.ignore()
    if failures:
        raise failures[0]
    if status:
        raise SystemExit(status)
