"""``rotor-sim modes`` and ``rotor-sim coefficients``: JSON equals the core's ``as_dict()``."""

import json
import math

import pytest

from rotor_sim_ros.core.linearize import bearing_coefficients, modal_analysis
from rotor_sim_ros.core.modelfile import load_model
from rotor_sim_ros.core.system import RotorSystem
from rotor_sim_ros.paths import resolve_model
from rotor_sim_ros.tools import cli


def _system(name):
    return RotorSystem(load_model(resolve_model(name)))


def _json(capsys, args):
    assert cli.main(args) == 0
    return json.loads(capsys.readouterr().out)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["jeffcott", "compressor8_tpb_sfd"])
def test_modes_json_equals_core(capsys, name):
    assert _json(capsys, ["modes", name, "--json"]) == modal_analysis(_system(name)).as_dict()
    got = _json(capsys, ["modes", name, "--json", "--rpm", "2400", "--n-modes", "4"])
    want = modal_analysis(_system(name), speed=2400 * math.pi / 30, n_modes=4).as_dict()
    assert got == want and len(got["frequency"]) == 4


@pytest.mark.parametrize("name", ["jeffcott", "compressor8_tpb"])
def test_coefficients_json_equals_core(capsys, name):
    got = _json(capsys, ["coefficients", name, "--json"])
    assert got == [c.as_dict() for c in bearing_coefficients(_system(name))]
    assert len(got) == 2 and {"kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy"} <= set(
        got[0])
    got = _json(capsys, ["coefficients", name, "--json", "--speed", "250", "--whirl-ratio",
                         "0.5"])
    want = [c.as_dict() for c in bearing_coefficients(_system(name), speed=250.0,
                                                      whirl_ratio=0.5)]
    assert got == want and got[0]["whirl"] == 125.0


def test_tables(capsys):
    modes = modal_analysis(_system("jeffcott"))
    assert cli.main(["modes", "jeffcott"]) == 0
    out = capsys.readouterr().out
    assert "f (Hz)" in out and "f (rpm)" in out and "log dec" in out and "whirl" in out
    rows = [line.split() for line in out.splitlines()[2:]]
    assert len(rows) == len(modes.frequency)
    for row, f, ld, w in zip(rows, modes.frequency_hz, modes.log_decrement, modes.whirl,
                             strict=True):
        assert float(row[1]) == pytest.approx(f, abs=1e-3)
        assert float(row[2]) == pytest.approx(f * 60, abs=0.1)
        assert float(row[4]) == pytest.approx(ld, abs=1e-4) and row[6] == w
    coefs = bearing_coefficients(_system("jeffcott"))
    assert cli.main(["coefficients", "jeffcott"]) == 0
    out = capsys.readouterr().out
    assert "K (N/m)" in out and "C (N*s/m)" in out and "bearing left" in out
    assert f"{coefs[0].K[0, 0]:.5g}" in out and f"{coefs[1].C[1, 1]:.5g}" in out


def test_linear_model_has_no_bearings(capsys):
    assert _json(capsys, ["coefficients", "jeffcott_linear", "--json"]) == []
    assert cli.main(["coefficients", "jeffcott_linear"]) == 0
    assert "no tilting-pad bearings" in capsys.readouterr().out


@pytest.mark.parametrize("args, words", [
    (["modes", "nope"], ["model 'nope' not found"]),
    (["modes", "jeffcott", "--speed", "0"], ["--speed", "> 0"]),
    (["modes", "jeffcott", "--speed", "100", "--rpm", "1000"], ["not allowed with"]),
    (["coefficients", "jeffcott", "--whirl-ratio", "-1"], ["--whirl-ratio"]),
    (["coefficients"], ["MODEL"]),
])
def test_bad_arguments(capsys, args, words):
    assert cli.main(args) == 2
    err = capsys.readouterr().err
    for w in words:
        assert w in err, err


def test_modes_lists_kinds_and_writes_a_campbell_diagram(tmp_path, capsys):
    out = tmp_path / "campbell.png"
    assert cli.main(["modes", "jeffcott", "--n-modes", "6", "--campbell", str(out),
                     "--max-rpm", "6000", "--points", "6"]) == 0
    text = capsys.readouterr().out
    assert "kind" in text.splitlines()[1] and " rotor" in text
    assert f"{out}: Campbell diagram, 6 speeds up to 6000 rpm" in text
    assert out.stat().st_size > 20_000
    assert cli.main(["modes", "jeffcott", "--campbell", str(tmp_path / "c.txt")]) == 2
    assert "must end in .png" in capsys.readouterr().err
    assert cli.main(["modes", "jeffcott", "--campbell", str(out), "--points", "1"]) == 2
    assert "must be in [2, 200]" in capsys.readouterr().err
