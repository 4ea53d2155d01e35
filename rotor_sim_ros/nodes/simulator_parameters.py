"""The simulator node's parameters: descriptors, ranges and how model and scenario are found.

The run settings take their defaults, ranges and messages from
:mod:`~rotor_sim_ros.core.run_config`, as ``rotor-sim simulate`` does (``docs/topics.md``,
Parameters).
"""

from __future__ import annotations

from rcl_interfaces.msg import ParameterDescriptor

from ..core import run_config
from ..core.controls import MAX_SPEED
from ..core.scenario import Scenario
from ..core.scenariofile import load_scenario
from ..core.schema import ModelFileError
from ..paths import resolve_model, resolve_scenario
from .entry import ConfigurationError, int_range, setting_descriptor

DEFAULT_MODEL = "compressor8_tpb"  # when neither the parameter nor the scenario names one
RUN_LABELS = {name: f"parameter {name}"
              for name in ("dt", "tolerance", "sample_rate", "samples_per_rev", "chunk_duration")}

PARAMETERS = {
    "model": ("", ParameterDescriptor(
        description="model name in <config>/models or path to a model file; '' = the "
                    f"scenario's model if it names one, else {DEFAULT_MODEL}",
        read_only=True)),
    "scenario": ("residual_unbalance", ParameterDescriptor(
        description="scenario name in <config>/scenarios or path; '' = none (no events)",
        read_only=True)),
    "method": (run_config.DEFAULT_METHOD, ParameterDescriptor(
        description="integration method: rosw (fast: Craig-Bampton + Rosenbrock-W) | rk4 "
                    "(the paper's: full model, RK4 at the model's dt)", read_only=True)),
    **{name: (run_config.default(name), setting_descriptor(name))
       for name in ("dt", "tolerance", "sample_rate", "samples_per_rev", "chunk_duration",
                    "qos_depth", "seed")},
    **{name: (run_config.default(name), setting_descriptor(name, read_only=False))
       for name in ("real_time_factor", "speed_rate")},
    "start_paused": (False, ParameterDescriptor(
        description="start paused: publish the descriptions and wait for ~/resume before the "
                    "first chunk", read_only=True)),
    "wait_for_subscribers": (0, ParameterDescriptor(
        description="hold the first chunk until this many subscriptions match the probes "
                    "topic (0: start at once)", read_only=True,
        integer_range=int_range(0, 1000))),
}
"""Parameters known before the model is loaded: name → (default, descriptor)."""

CONTROLS = {
    "unbalance_magnitudes": "unbalance per node of unbalance_nodes, kg·m (each >= 0)",
    "unbalance_phases_deg": "unbalance phase per node of unbalance_nodes, degrees",
    "speed": f"target shaft speed, rad/s (0, {MAX_SPEED:g}]; reached at speed_rate",
}
"""The live controls (declared once the model is loaded): name → description."""


def load_inputs(model: str, scenario: str) -> tuple[Scenario | None, str, str]:
    """Return the scenario, the model file to run and where that choice came from.

    From the ``model`` and ``scenario`` parameters; raises :class:`ConfigurationError`.
    """
    loaded = None
    if scenario:
        try:
            loaded = load_scenario(resolve_scenario(scenario), resolve_model)
        except FileNotFoundError as exc:
            raise ConfigurationError(f"parameter scenario: {exc}") from None
        except ModelFileError as exc:
            raise ConfigurationError(str(exc)) from None
    if not model:
        if loaded is not None and loaded.model is not None:
            return loaded, loaded.model, f"scenario {loaded.name}"
        model = DEFAULT_MODEL
    try:
        return loaded, str(resolve_model(model)), "parameter model"
    except FileNotFoundError as exc:
        raise ConfigurationError(f"parameter model: {exc}") from None
