"""Run settings: one range table for the node and the CLI, the anti-alias and memory checks."""

import math

import numpy as np
import pytest

from rotor_sim_ros.core import run_config
from rotor_sim_ros.core.modelfile import load_model
from rotor_sim_ros.core.output import OutputStage
from rotor_sim_ros.core.resample import CUTOFF
from rotor_sim_ros.core.simulation import Simulation
from rotor_sim_ros.paths import resolve_model

LABELS = {"sample_rate": "--sample-rate", "samples_per_rev": "--samples-per-rev",
          "chunk_duration": "--chunk-duration"}


@pytest.fixture(scope="module")
def jeffcott():
    return load_model(resolve_model("jeffcott"))


def test_range_messages_name_the_setting_and_the_range():
    with pytest.raises(run_config.RunConfigError) as exc:
        run_config.check("sample_rate", 1e9, "parameter sample_rate")
    assert str(exc.value).startswith("parameter sample_rate = 1e+09: must be in [1, 1e+06] Hz")
    for name, setting in run_config.SETTINGS.items():
        run_config.check(name, setting.default)  # every default is inside its range
        assert setting.problem(setting.hi * 2 + 1) is not None
        assert setting.problem(math.nan) is not None


def test_band_check_follows_the_lowpass_passband(jeffcott):
    """The output filter passes CUTOFF·fs/2: 2X of the running speed must be inside it."""
    f1 = jeffcott.speed / (2 * math.pi)  # 50 Hz
    edge = 2 * 2.0 * f1 / CUTOFF  # the lowest rate that passes 2X
    run_config.check_band(edge * 1.001, 0, [jeffcott.speed], "--sample-rate")
    with pytest.raises(run_config.RunConfigError, match=r"--sample-rate = 100 Hz.*at least 222"):
        run_config.check_band(100.0, 0, [jeffcott.speed], "--sample-rate")
    # a scenario's faster target speed counts
    with pytest.raises(run_config.RunConfigError):
        run_config.check_band(edge * 1.001, 0, [jeffcott.speed, 2 * jeffcott.speed], "x")
    # synchronous sampling: CUTOFF·N/2 orders, whatever the speed
    assert run_config.passband_order(None, 5, 1e3) == pytest.approx(CUTOFF * 2.5)
    run_config.check_band(None, 5, [1e3], "samples_per_rev")
    with pytest.raises(run_config.RunConfigError, match="at least 5 samples per revolution"):
        run_config.check_band(None, 4, [1e3], "samples_per_rev")


def test_the_rejected_rate_really_publishes_flat_probes(jeffcott):
    """What the band check prevents: at 100 Hz the 50 Hz 1X of the Jeffcott is above the
    45 Hz passband edge, and the probe signal is attenuated by orders of magnitude."""
    amplitude = {}
    for rate in (100.0, 2000.0):
        sim = Simulation(jeffcott, method="rosw")
        stage = OutputStage(sim, rate)
        out = [stage.process(sim.advance(round(0.1 / sim.dt))) for _ in range(6)]
        probes = np.concatenate([c.data["probes"] for c in out if c.n], axis=1)
        late = probes[:, probes.shape[1] // 2:]
        amplitude[rate] = np.ptp(late - late.mean(axis=1, keepdims=True), axis=1).max()
    assert amplitude[100.0] < 0.1 * amplitude[2000.0]


def test_memory_check_scales_with_rate_and_chunk(jeffcott):
    sim = Simulation(jeffcott, method="rosw")
    stage = OutputStage(sim, 25600.0)
    n_steps = round(0.05 / sim.dt)
    need = run_config.check_run(stage, n_steps, LABELS)
    channels = sum(len(c) for c in stage.channels.values())
    n_out = math.ceil(n_steps * sim.dt * 25600.0) + 1
    assert need == run_config.chunk_bytes(n_steps, n_out, channels)
    with pytest.raises(run_config.RunConfigError) as exc:
        run_config.check_run(stage, n_steps, LABELS, available=int(need / 0.5) - 1)
    text = str(exc.value)
    assert "--sample-rate 25600 Hz with --chunk-duration 0.05 s" in text
    assert "lower the sample rate or the chunk duration" in text
    run_config.check_run(stage, n_steps, LABELS, available=int(need / 0.5) + 1)
    # a publisher's history counts with every chunk it holds
    assert run_config.chunk_bytes(10, 20, 3, history=50) - run_config.chunk_bytes(10, 20, 3) \
        == 8 * 50 * 20 * 3


def test_available_memory_is_positive():
    assert run_config.available_memory() > 0


def test_method_names_and_tolerances_match_the_integrators():
    """``run_config`` names the methods, which of them have a tolerance and its default
    without loading the kernels: the same as the integrator classes say."""
    from rotor_sim_ros.core.simulation import METHODS

    assert set(run_config.METHOD_NAMES) == set(METHODS)
    with_tolerance = {name: cls.default_tolerance for name, (cls, _) in METHODS.items()
                      if getattr(cls, "default_tolerance", None) is not None}
    assert set(run_config.TOLERANCE_METHODS) == set(with_tolerance)
    assert set(with_tolerance.values()) == {run_config.default("tolerance")}


def test_tolerance_reaches_the_fast_method_and_rk4_refuses_one(jeffcott):
    """``tolerance`` is the fast method's (its integrator's error scale follows it); RK4 has
    none: the run refuses another value and a direct ``Simulation`` any."""
    from rotor_sim_ros.core.run import open_run

    sim = Simulation(jeffcott, method="rosw", tolerance=1e-5)
    assert sim.tolerance == sim.integrator.tolerance == 1e-5
    default = Simulation(jeffcott, method="rosw").integrator
    np.testing.assert_allclose(sim.integrator._scale, 1e-2 * default._scale)
    assert Simulation(jeffcott, method="rk4").tolerance is None
    with pytest.raises(ValueError, match="tolerance = 0.0001: method 'rk4' has no error"):
        Simulation(jeffcott, method="rk4", tolerance=1e-4)
    labels = {**LABELS, "dt": "--dt", "tolerance": "--tolerance"}
    config = run_config.RunConfig(method="rk4", tolerance=1e-4, sample_rate=2560.0)
    with pytest.raises(run_config.RunConfigError, match=r"--tolerance = 0.0001: method 'rk4'"):
        open_run(jeffcott, None, config, lambda stage: None, labels)
    config = run_config.RunConfig(tolerance=0.5, sample_rate=2560.0)
    with pytest.raises(run_config.RunConfigError, match=r"--tolerance = 0.5: must be in"):
        open_run(jeffcott, None, config, lambda stage: None, labels)
    run = open_run(jeffcott, None, run_config.RunConfig(method="rk4", sample_rate=2560.0),
                   lambda stage: None, labels)
    assert run.sim.tolerance is None
