"""``rotor-sim plot``: the PNGs exist, are not blank, and every axes is labelled with units."""

import re

import numpy as np
import pytest

pytest.importorskip("rclpy")
pytest.importorskip("matplotlib")

from matplotlib.image import imread  # noqa: E402

from rotor_sim_ros.core.modelfile import load_model  # noqa: E402
from rotor_sim_ros.paths import resolve_model  # noqa: E402
from rotor_sim_ros.tools import cli  # noqa: E402
from rotor_sim_ros.tools.bag import read_streams  # noqa: E402
from rotor_sim_ros.tools.plots import build_figures  # noqa: E402

UNIT = re.compile(r"(µm|mrad|\bN\b|\bs\b|Hz|deg|rpm|cpm)")
SFD_FILES = {"orbit_bearings.png", "orbit_nodes.png", "orbit_housings.png", "probes.png",
             "spectrum_left_x.png", "waterfall_left_x.png", "bearing_forces.png",
             "pads_left.png", "pads_right.png", "trend.png", "centreline.png",
             "full_spectrum_left_x_left_y.png", "full_spectrum_right_x_right_y.png",
             "orbit_left_x_left_y.png", "orbit_right_x_right_y.png"}
RUNUP = """format: rotor_sim_ros/scenario/1
name: jeffcott_ramp
model: jeffcott
duration: 1.2
events:
  - {time: 0.05, name: ramp, set_speed: {speed_rpm: 4200.0, rate: 120.0}}
"""


@pytest.fixture(scope="module")
def sfd_bag(tmp_path_factory):
    out = tmp_path_factory.mktemp("plot") / "sfd.mcap"
    assert cli.main(["simulate", "compressor8_tpb_sfd", "--duration", "0.3", "--out",
                     str(out), "--no-progress"]) == 0
    return out


def _axes_with_data(fig):
    return [ax for ax in fig.axes
            if (ax.lines or ax.collections) and ax.get_label() != "<colorbar>"]


def test_figures_have_units_titles_and_legends(sfd_bag):
    figures = build_figures(read_streams(sfd_bag))
    assert set(figures) == SFD_FILES
    for name, fig in figures.items():
        axes = _axes_with_data(fig)
        assert axes, name
        for ax in axes:
            assert UNIT.search(ax.get_xlabel()), (name, ax.get_xlabel())
            assert UNIT.search(ax.get_ylabel()), (name, ax.get_ylabel())
            assert ax.get_title() or fig.get_suptitle(), name
        if not name.startswith("waterfall"):
            assert all(ax.get_legend() is not None for ax in axes), name
    waterfall = figures["waterfall_left_x.png"]
    assert any("µm pk-pk" in ax.get_ylabel() for ax in waterfall.axes)  # the colour bar
    spectrum = _axes_with_data(figures["spectrum_left_x.png"])[0]
    assert "µm pk-pk" in spectrum.get_ylabel() and "Hann" in spectrum.get_title()


def test_clearance_circles_come_from_the_model(sfd_bag):
    model = load_model(resolve_model("compressor8_tpb_sfd"))
    figures = build_figures(read_streams(sfd_bag))
    for fname, radius in (("orbit_bearings.png", model.supports[0].tilting_pad.bearing_clearance),
                          ("orbit_housings.png", model.supports[0].damper.clearance)):
        ax = _axes_with_data(figures[fname])[0]
        circle = next(line for line in ax.lines if "clearance" in line.get_label())
        r = np.hypot(*circle.get_data())
        np.testing.assert_allclose(r, radius * 1e6, rtol=1e-12)
        assert f"{radius * 1e6:.1f} µm" in circle.get_label()
        orbit = next(line for line in ax.lines if line.get_label() == "orbit")
        assert np.max(np.hypot(*orbit.get_data())) < radius * 1e6


@pytest.mark.slow
def test_plot_command_writes_non_blank_pngs(sfd_bag, tmp_path, capsys):
    out = tmp_path / "png"
    assert cli.main(["plot", str(sfd_bag), "--out", str(out), "--t0", "0.05",
                     "--probe", "right_y"]) == 0
    printed = capsys.readouterr().out.split()
    names = {p.rsplit("/", 1)[-1] for p in printed}
    assert names == (SFD_FILES - {"spectrum_left_x.png", "waterfall_left_x.png"}) | {
        "spectrum_right_y.png", "waterfall_right_y.png"}
    for p in printed:
        path = out / p.rsplit("/", 1)[-1]
        assert path.stat().st_size > 20_000, path
        pixels = imread(path)[..., :3]
        assert pixels.std() > 0.05, path  # not a blank canvas
        assert (pixels.reshape(-1, 3).std(axis=0) > 0).all()


def test_plot_time_window_and_errors(sfd_bag, tmp_path, capsys):
    rec = read_streams(sfd_bag, 0.1, 0.2)
    t = rec.stream("journal").times
    assert t[0] >= 0.1 - 1e-12 and t[-1] <= 0.2 + 1e-12
    assert cli.main(["plot", str(sfd_bag), "--out", str(tmp_path), "--probe", "nope"]) == 2
    assert "no probe 'nope'" in capsys.readouterr().err
    assert cli.main(["plot", str(tmp_path / "missing.mcap"), "--out", str(tmp_path)]) == 2
    assert "does not exist" in capsys.readouterr().err
    assert cli.main(["plot", str(sfd_bag), "--out", str(tmp_path), "--t0", "5"]) == 2
    assert "no samples" in capsys.readouterr().err
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"not an mcap file")
    assert cli.main(["plot", str(junk), "--out", str(tmp_path)]) == 2
    assert "not a readable MCAP bag" in capsys.readouterr().err


def test_no_clearance_without_model_information(sfd_bag):
    rec = read_streams(sfd_bag)
    figures = build_figures(rec, summary={})
    ax = _axes_with_data(figures["orbit_bearings.png"])[0]
    assert "clearance unknown" in ax.get_title()
    assert not any("clearance" in line.get_label() for line in ax.lines)


@pytest.fixture(scope="module")
def runup_bag(tmp_path_factory):
    d = tmp_path_factory.mktemp("runup")
    (d / "ramp.yaml").write_text(RUNUP)
    out = d / "ramp.mcap"
    assert cli.main(["simulate", "--scenario", str(d / "ramp.yaml"), "--out", str(out),
                     "--no-progress"]) == 0
    return out


def test_runup_gives_bode_polar_and_cascade_from_the_tracked_vectors(runup_bag):
    from rotor_sim_ros.monitoring.diagnostic_data import order_track

    rec = read_streams(runup_bag)
    figures = build_figures(rec)
    assert {"bode.png", "polar.png", "cascade_left_x.png"} <= set(figures)
    probes, kp = rec.stream("probes"), rec.stream("keyphasor")
    track = order_track(probes.data, kp.channel("shaft_angle"), kp.channel("shaft_speed"),
                        probes.times, (0.5, 1.0, 2.0), 8)
    amp_axes = figures["bode.png"].axes[0]  # left_x amplitude
    one_x = next(line for line in amp_axes.lines if line.get_label() == "1X")
    rpm, um = one_x.get_data()
    np.testing.assert_allclose(rpm, track.speed_rpm)
    np.testing.assert_allclose(um, 2e6 * track.amplitude[:, 0, 1])
    assert "speed, rpm" in figures["bode.png"].axes[-1].get_xlabel()
    # the cascade's 1X line passes through every block's own speed, not the mean speed
    ax = figures["cascade_left_x.png"].axes[0]
    lines = [ln for ln in ax.lines if ln.get_linestyle() == ":"]
    f, block_rpm = lines[1].get_data()  # orders 0.5, 1, 2, 3
    np.testing.assert_allclose(f, block_rpm / 60.0, rtol=1e-12)
    assert np.ptp(block_rpm) > 800.0
    wf = figures["waterfall_left_x.png"].axes[0]
    f_wf, t_wf = next(ln for ln in wf.lines if ln.get_linestyle() == ":").get_data()
    assert np.ptp(f_wf) > 5.0  # 0.5X moves with the speed (the mean would be a vertical line)


def test_spectrum_units_and_log_amplitude(sfd_bag):
    rec = read_streams(sfd_bag)
    for unit, word, scale in (("cpm", "cpm", 60.0), ("orders", "orders", 1.0 / (8000 / 60))):
        ax = _axes_with_data(build_figures(rec, freq_units=unit)["spectrum_left_x.png"])[0]
        assert word in ax.get_xlabel()
        hz = _axes_with_data(build_figures(rec)["spectrum_left_x.png"])[0]
        np.testing.assert_allclose(ax.lines[0].get_xdata(), hz.lines[0].get_xdata() * scale,
                                   rtol=2e-3)
    log = build_figures(rec, log=True)
    assert _axes_with_data(log["spectrum_left_x.png"])[0].get_yscale() == "log"
    assert _axes_with_data(log["trend.png"])[0].get_yscale() == "log"


def test_probe_titles_leave_out_the_dc_drift():
    from rotor_sim_ros.tools.plots import probe_title

    phi = np.linspace(0, 2 * np.pi * 50, 20001)
    x = 5e-6 * np.cos(phi) + np.linspace(0.0, 3e-5, phi.size)  # 30 µm of drift
    title = probe_title("left_x", x, phi)
    assert title.startswith("probe left_x: 10.") and "drift 29." in title
    assert f"{np.ptp(x) * 1e6:.2f}" in probe_title("left_x", x, None)  # no keyphasor: max − min
