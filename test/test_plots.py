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

UNIT = re.compile(r"(µm|mrad|\bN\b|\bs\b|Hz)")
SFD_FILES = {"orbit_bearings.png", "orbit_nodes.png", "orbit_housings.png", "probes.png",
             "spectrum_left_x.png", "waterfall_left_x.png", "bearing_forces.png",
             "pads_left.png", "pads_right.png"}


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
