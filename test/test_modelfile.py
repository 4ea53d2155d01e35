"""Model and scenario files: the shipped files, the schema's checks and name resolution."""

from __future__ import annotations

import ast
import json
import math
import re
import shutil
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg
import yaml

import rotor_sim_ros
from rotor_sim_ros import paths
from rotor_sim_ros.core.modelfile import load_model, model_from_dict
from rotor_sim_ros.core.scenario import check_speed
from rotor_sim_ros.core.scenariofile import load_scenario, scenario_from_dict
from rotor_sim_ros.core.schema import ModelFileError, YamlLoader
from rotor_sim_ros.core.squeeze_film import D_CONTACT
from rotor_sim_ros.core.system import RotorSystem
from rotor_sim_ros.core.tilting_pad import P_CONTACT, pad_mass_properties
from rotor_sim_ros.core.turbulence import RE_MAX

SOURCE_CONFIG = Path(rotor_sim_ros.__file__).resolve().parent.parent / "config"
MODELS = sorted(p.stem for p in (SOURCE_CONFIG / "models").glob("*.yaml"))
SCENARIOS = sorted(p.stem for p in (SOURCE_CONFIG / "scenarios").glob("*.yaml"))

# Totals of the project's reconstruction of the paper's rotor (the compressor files hold it).
JSON_ROTOR_MASS = 1292.28
JSON_SHAFT_MASS = 620.5639652155782
JSON_LENGTH = 2.9591


def model_path(name: str) -> Path:
    return SOURCE_CONFIG / "models" / f"{name}.yaml"


def scenario_path(name: str) -> Path:
    return SOURCE_CONFIG / "scenarios" / f"{name}.yaml"


def raw(path: Path) -> dict:
    """The file's data with YAML aliases broken up (so that edits touch one place only)."""
    return json.loads(json.dumps(yaml.safe_load(path.read_text())))


# -- shipped files ------------------------------------------------------------------------------

def test_expected_files_are_shipped():
    assert MODELS == ["compressor8_tpb", "compressor8_tpb_sfd", "jeffcott", "jeffcott_linear",
                      "jeffcott_plain", "jeffcott_sfd"]
    assert SCENARIOS == ["api_baseline", "case1_16x", "case2_32x_sfd", "case2_32x_tpb",
                         "fault_crack_growth", "fault_looseness", "fault_misalignment",
                         "fault_oil_whip",
                         "fault_pad_wear", "fault_pivot_damage", "fault_rub_full",
                         "fault_rub_partial", "fault_sfd_jump", "fault_sfd_lockup",
                         "fault_sfd_starvation",
                         "fault_thermal_bow",
                         "impeller_loss_4x",
                         "jeffcott_step", "residual_unbalance", "runup_coastdown"]


@pytest.mark.parametrize("name", MODELS)
def test_shipped_model_loads(name):
    m = load_model(model_path(name))
    assert m.name == name
    assert m.description
    assert m.source == str(model_path(name).resolve())
    for u in m.unbalance:
        assert 0 <= u.node < m.rotor.n_nodes


@pytest.mark.parametrize("name", MODELS + SCENARIOS)
def test_shipped_files_read_the_same_with_plain_safe_load(name):
    """Shipped numbers are written so that YAML 1.1 readers (yaml.safe_load) see numbers too."""
    path = model_path(name) if name in MODELS else scenario_path(name)
    ours = yaml.load(path.read_text(), Loader=YamlLoader)
    assert yaml.safe_load(path.read_text()) == ours


@pytest.mark.parametrize("name", SCENARIOS)
def test_shipped_scenario_loads(name):
    s = load_scenario(scenario_path(name), paths.resolve_model)
    assert s.name == name
    assert s.description
    assert s.duration > 0
    times = [e.time for e in s.events]
    assert times == sorted(times)
    if s.model is None:  # a scenario for any model (api_baseline, residual_unbalance)
        assert not s.events
        return
    assert Path(s.model).is_file() and Path(s.model).is_absolute()
    model = load_model(s.model)
    for e in s.events:
        for u in e.set_unbalance or ():
            assert 0 <= u.node < model.rotor.n_nodes


@pytest.mark.parametrize("name", ["compressor8_tpb", "compressor8_tpb_sfd"])
def test_compressor_totals_equal_the_json(name):
    m = load_model(model_path(name))
    r = m.rotor
    assert r.n_nodes == 31 and len(r.elements) == 30 and len(r.disks) == 8
    assert r.mass == pytest.approx(JSON_ROTOR_MASS, rel=1e-6)
    assert sum(e.mass for e in r.elements) == pytest.approx(JSON_SHAFT_MASS, rel=1e-6)
    assert r.nodes_z[-1] - r.nodes_z[0] == pytest.approx(JSON_LENGTH, abs=1e-9)
    assert sum(e.length for e in r.elements) == pytest.approx(JSON_LENGTH, abs=1e-9)
    assert [d.node for d in r.disks] == [7, 9, 11, 13, 17, 19, 21, 23]
    assert dict(m.disk_names) == {f"disk{k + 1}": n for k, n in
                                  enumerate([7, 9, 11, 13, 17, 19, 21, 23])}
    assert all(e.shear_coefficient is None for e in r.elements)   # Cowper per element
    assert r.damping.kind == "none"
    assert [s.node for s in m.supports] == [4, 26]
    # Table 4's API unbalance is the total over disks #4 and #5: half at each
    assert [(u.node, u.magnitude, u.phase) for u in m.unbalance] == [(13, 1.025e-3, 0.0),
                                                                     (17, 1.025e-3, 0.0)]
    assert m.speed == 837.76 and m.gravity == 9.80665 and m.dt == 8e-6
    assert m.record_nodes == (13, 17)


def test_compressor_dof_count_is_the_papers_144():
    for name, expected in (("compressor8_tpb", 140), ("compressor8_tpb_sfd", 144)):
        m = load_model(model_path(name))
        n_pads = sum(len(s.tilting_pad.pads) for s in m.tilting_pad_supports)
        n_dof = m.rotor.n_dof + 2 * n_pads + 2 * len(m.damper_supports)
        assert n_dof == expected
    assert 31 * 4 + 8 * 2 + 2 * 2 == 144


@pytest.mark.parametrize("name", ["compressor8_tpb", "compressor8_tpb_sfd"])
def test_compressor_bearings_are_table_1(name):
    m = load_model(model_path(name))
    for s in m.supports:
        b = s.tilting_pad
        assert (b.diameter, b.length, b.pad_clearance) == (0.1524, 0.1524, 1.524e-4)
        assert b.bearing_clearance == pytest.approx(1.524e-4, rel=1e-12)
        assert (b.viscosity, b.density, b.n_elements, b.axial_exponent) == (0.0115, 861.0, 30,
                                                                             2.25)
        assert b.turbulence and b.cavitation == "reynolds" and b.pivot_force == "printed"
        assert [p.pivot_angle for p in b.pads] == pytest.approx(
            [(2 * k - 1) * math.pi / 4 for k in (1, 2, 3, 4)])
        for p in b.pads:
            assert p.arc == pytest.approx(5 * math.pi / 12)
            assert p.leading_edge == pytest.approx(p.pivot_angle - 5 * math.pi / 24)
            assert (p.offset, p.preload) == (0.5, 0.0)
            assert (p.pivot_stiffness, p.pivot_damping) == (8.756e8, 350.0)
            assert (p.rot_stiffness, p.rot_damping) == (226.0, 0.226)


def test_compressor_dampers_are_table_2():
    m = load_model(model_path("compressor8_tpb_sfd"))
    assert [s.name for s in m.damper_supports] == ["left", "right"]
    for s in m.damper_supports:
        d = s.damper
        assert d.node == s.node
        assert (d.housing_mass, d.length, d.diameter, d.clearance, d.viscosity) == (
            27.22, 0.1524, 0.254, 5.08e-4, 0.04)
        assert (d.n_elements, d.axial_exponent, d.cavitation) == (120, 2.0, "reynolds")
        assert d.centering_stiffness == 0.0 and d.centering_damping == 0.0
    assert load_model(model_path("compressor8_tpb")).damper_supports == ()


@pytest.mark.parametrize("name", ["compressor8_tpb", "compressor8_tpb_sfd", "jeffcott"])
def test_pad_mass_and_inertia_come_from_the_stated_geometry(name):
    data = raw(model_path(name))
    m = load_model(model_path(name))
    for entry, support in zip(data["supports"], m.supports, strict=True):
        b = support.tilting_pad
        geo = entry["bearing"]["pads"]["geometry"]
        for p in b.pads:
            mass, inertia = pad_mass_properties(b.radius, b.pad_clearance, b.length, p.arc,
                                                p.offset, geo["thickness"], geo["density"])
            assert p.mass == pytest.approx(mass, rel=1e-4)
            assert p.inertia == pytest.approx(inertia, rel=1e-4)


def pinned_pinned_first_critical(model) -> float:
    """First bending natural frequency (rad/s) with x, y held at the support nodes."""
    M, K, _, _ = model.rotor.matrices()
    held = [4 * s.node + c for s in model.supports for c in (0, 1)]
    keep = [i for i in range(model.rotor.n_dof) if i not in held]
    w2 = scipy.linalg.eigh(K[np.ix_(keep, keep)], M[np.ix_(keep, keep)], eigvals_only=True)
    return float(np.sqrt(w2[0]))


def test_jeffcott_rotor_and_its_first_critical():
    m = load_model(model_path("jeffcott"))
    r = m.rotor
    assert r.nodes_z[-1] == pytest.approx(0.8) and len(r.elements) == 8
    assert all(e.od == 0.04 and e.id_ == 0.0 for e in r.elements)
    (disk,) = r.disks
    radius = 0.115
    assert (disk.node, disk.m) == (4, 15.0)
    assert disk.Ip == pytest.approx(disk.m * radius**2 / 2)
    assert disk.Id == pytest.approx(disk.m * radius**2 / 4)
    assert [s.node for s in m.supports] == [0, 8]
    for s in m.supports:
        b = s.tilting_pad
        assert b.bearing_clearance == pytest.approx(40e-6)
        assert b.pads[0].preload == pytest.approx(0.2)
        assert not b.turbulence
        assert [math.degrees(p.pivot_angle) for p in b.pads] == pytest.approx([45, 135, 225, 315])
    assert m.speed == pytest.approx(3000 * 2 * math.pi / 60)

    w1 = pinned_pinned_first_critical(m)
    el = r.elements[0]
    k_shaft = 48 * el.E * el.inertia / 0.8**3
    m_shaft = sum(e.mass for e in r.elements)
    w_jeffcott = math.sqrt(k_shaft / (disk.m + 17 / 35 * m_shaft))
    assert w1 == pytest.approx(w_jeffcott, rel=0.01)
    assert f"{w1:.0f} rad/s" in m.description
    assert 1.0 < w1 / m.speed < 1.3        # runs below its pinned-pinned bending critical


def test_jeffcott_linear_supports_and_critical():
    m = load_model(model_path("jeffcott_linear"))
    ref = load_model(model_path("jeffcott"))
    assert m.rotor == ref.rotor
    for s in m.supports:
        lb = s.linear
        assert (lb.kxx, lb.kyy, lb.kxy, lb.kyx) == (2e7, 2e7, 0.0, 0.0)
        assert (lb.cxx, lb.cyy, lb.cxy, lb.cyx) == (2e3, 2e3, 0.0, 0.0)
    M, K, _, _ = m.rotor.matrices()
    K = K.copy()
    for s in m.supports:
        for c in (0, 1):
            K[4 * s.node + c, 4 * s.node + c] += 2e7
    w1 = float(np.sqrt(scipy.linalg.eigh(K, M, eigvals_only=True)[0]))
    assert f"{w1:.0f} rad/s" in m.description
    assert w1 < pinned_pinned_first_critical(m)


def test_scenario_contents():
    s = load_scenario(scenario_path("case1_16x"), paths.resolve_model)
    assert s.duration == 9.0 and s.unbalance is None
    (ev,) = s.events
    assert ev.time == 3.0 and ev.set_speed is None
    # the paper's 16× and 32× API (2.05e-3 kg·m) are totals: half at each of the two disks
    api = 2.05e-3
    assert [(u.node, u.magnitude) for u in ev.set_unbalance] == [
        (13, pytest.approx(16 * api / 2)), (17, pytest.approx(16 * api / 2))]
    expected = {"case2_32x_tpb": ("compressor8_tpb", 0.2, 32 * api / 2),
                "case2_32x_sfd": ("compressor8_tpb_sfd", 0.2, 32 * api / 2),
                "impeller_loss_4x": ("compressor8_tpb", 0.1, 4 * api / 2)}
    for name, (model, t, mag) in expected.items():
        s = load_scenario(scenario_path(name), paths.resolve_model)
        assert Path(s.model).stem == model
        (ev,) = s.events
        assert ev.time == t
        assert [(u.node, u.magnitude) for u in ev.set_unbalance] == [(13, pytest.approx(mag)),
                                                                     (17, pytest.approx(mag))]
    assert load_scenario(scenario_path("api_baseline"), paths.resolve_model).events == ()
    js = load_scenario(scenario_path("jeffcott_step"), paths.resolve_model)
    (ev,) = js.events
    base = load_model(js.model).unbalance[0].magnitude
    assert ev.time == 0.5 and ev.set_unbalance[0].magnitude == pytest.approx(4 * base)


# -- defaults and mappings ----------------------------------------------------------------------

def minimal_model() -> dict:
    """The jeffcott model with every optional field removed."""
    d = raw(model_path("jeffcott"))
    for key in ("description", "probes", "outputs", "integration", "sensor_noise"):
        d.pop(key, None)
    for key in ("shear_coefficient", "damping", "disks"):
        d["rotor"].pop(key)
    d["operating"].pop("gravity")
    for s in d["supports"]:
        b = s["bearing"]
        for key in ("bearing_clearance", "n_elements", "axial_exponent", "turbulence",
                    "cavitation", "pivot_force"):
            b.pop(key)
        for key in ("offset", "pivot_damping", "rot_stiffness", "rot_damping"):
            b["pads"].pop(key)
    return d


def test_defaults_are_applied():
    m = model_from_dict(minimal_model(), "minimal")
    assert m.description == "" and m.gravity == 9.80665 and m.dt == 8e-6
    assert m.probe_noise == 0.0
    assert (m.record_nodes, m.disk_names, m.source) == ((), (), "minimal")
    assert m.rotor.disks == () and m.rotor.damping.kind == "none"
    assert all(e.shear_coefficient is None for e in m.rotor.elements)
    for s in m.supports:
        b = s.tilting_pad
        assert (b.n_elements, b.axial_exponent, b.turbulence) == (30, 2.25, True)
        assert (b.pivot_location, b.pad_weight, b.contact_threshold) == ("face", True, 0.0)
        assert (b.cavitation, b.pivot_force) == ("reynolds", "printed")
        for p in b.pads:
            assert (p.offset, p.preload) == (0.5, 0.0)
            assert (p.pivot_damping, p.rot_stiffness, p.rot_damping) == (0.0, 0.0, 0.0)
    assert [(p.name, p.node, p.angle, p.mount, p.support) for p in m.probes] == [
        ("left_x", 0, pytest.approx(math.pi / 4), "casing", None),
        ("left_y", 0, pytest.approx(3 * math.pi / 4), "casing", None),
        ("right_x", 8, pytest.approx(math.pi / 4), "casing", None),
        ("right_y", 8, pytest.approx(3 * math.pi / 4), "casing", None)]


def test_damper_defaults_and_housing_probe():
    d = raw(model_path("compressor8_tpb_sfd"))
    for key in ("n_elements", "axial_exponent", "cavitation", "centering_stiffness",
                "centering_damping"):
        d["supports"][1]["damper"].pop(key)
    d["probes"] = [{"name": "right_hx", "node": 26, "angle_deg": 45, "mount": "housing"},
                   {"name": "mid", "node": 15, "angle": 0.5}]
    m = model_from_dict(d)
    dmp = m.supports[1].damper
    assert (dmp.n_elements, dmp.axial_exponent, dmp.cavitation) == (120, 2.0, "reynolds")
    assert (dmp.centering_stiffness, dmp.centering_damping) == (0.0, 0.0)
    assert m.probes[0].support == "right" and m.probes[0].mount == "housing"
    assert m.probes[1].mount == "casing" and m.probes[1].support is None
    assert m.probes[1].angle == 0.5


def test_alternative_units_and_per_pad_lists():
    d = raw(model_path("jeffcott"))
    d["operating"] = {"speed": 314.0}
    for s in d["supports"]:
        b = s["bearing"]
        b.pop("bearing_clearance")
        b["preload"] = 0.2
        pads = b["pads"]
        pads["pivot_angles"] = [math.radians(a) for a in pads.pop("pivot_angles_deg")]
        pads["arc"] = [math.radians(80.0)] * 4
        pads.pop("arc_deg")
        pads["offset"] = [0.5, 0.6, 0.5, 0.6]
        pads.pop("mass")
        pads.pop("inertia")
    d["unbalance"] = [{"node": 4, "magnitude": 1e-4, "phase": 1.0}]
    m = model_from_dict(d)
    b = m.supports[0].tilting_pad
    assert m.speed == 314.0 and m.unbalance[0].phase == 1.0
    assert [p.offset for p in b.pads] == [0.5, 0.6, 0.5, 0.6]
    ref = pad_mass_properties(b.radius, b.pad_clearance, b.length, math.radians(80), 0.6,
                              0.008, 7850.0)
    assert (b.pads[1].mass, b.pads[1].inertia) == pytest.approx(ref)
    assert b.pads[0].inertia < b.pads[1].inertia     # an off-centre pivot raises the inertia


def test_contact_threshold_is_a_thickness_per_film_kind():
    d = raw(model_path("compressor8_tpb_sfd"))
    # one number: the same thickness (m) in the pads and in the dampers
    d["integration"]["contact_threshold"] = 1.524e-5
    m = model_from_dict(d)
    assert {s.tilting_pad.contact_threshold for s in m.supports} == {1.524e-5}
    assert {s.damper.contact_threshold for s in m.supports} == {1.524e-5}
    # or one per film kind
    d["integration"]["contact_threshold"] = {"pads": 1.0e-5, "dampers": 5.0e-5}
    m = model_from_dict(d)
    assert {s.tilting_pad.contact_threshold for s in m.supports} == {1.0e-5}
    assert {s.damper.contact_threshold for s in m.supports} == {5.0e-5}
    S = RotorSystem(m).arrays
    assert np.all(S.pad_params[:, P_CONTACT] == 1.0e-5)
    assert np.all(S.dmp_params[:, D_CONTACT] == 5.0e-5)
    d["integration"]["contact_threshold"] = 1.524e-4
    with pytest.raises(ModelFileError, match=r"integration\.contact_threshold = 0\.0001524: "
                                             r"must be in \[0, 0\.0001524\) \(m, below the pad "
                                             r"clearance 0\.0001524 of support 'left'\)"):
        model_from_dict(d)
    d["integration"]["contact_threshold"] = {"dampers": 6e-4}
    with pytest.raises(ModelFileError, match=r"integration\.contact_threshold\.dampers = 0\.0006: "
                                             r"must be in \[0, 0\.000508\)"):
        model_from_dict(d)
    tpb = raw(model_path("compressor8_tpb"))
    tpb["integration"]["contact_threshold"] = {"dampers": 1e-5}
    with pytest.raises(ModelFileError, match=r"contact_threshold\.dampers = 1e-05: must be in "
                                             r"\[0, 0\] \(m; 0 for a model without dampers\)"):
        model_from_dict(tpb)
    lin = raw(model_path("jeffcott_linear"))
    lin["integration"]["contact_threshold"] = 1e-6
    with pytest.raises(ModelFileError, match=r"contact_threshold = 1e-06: must be in \[0, 0\] "
                                             r"\(m; 0 for a model without pads\)"):
        model_from_dict(lin)


def test_yaml_12_floats_are_numbers(tmp_path):
    text = model_path("jeffcott").read_text().replace("2.0e+8", "2e8").replace("5.0e-5", "5e-5")
    assert "2e8" in text and "5e-5" in text
    path = tmp_path / "j.yaml"
    path.write_text(text)
    b = load_model(path).supports[0].tilting_pad
    assert b.pads[0].pivot_stiffness == 2e8 and b.pad_clearance == 5e-5


def test_scenario_model_relative_to_its_directory_and_set_speed(tmp_path):
    (tmp_path / "models").mkdir()
    (tmp_path / "scenarios").mkdir()
    shutil.copy(model_path("jeffcott"), tmp_path / "models" / "local.yaml")
    s = {"format": "rotor_sim_ros/scenario/1", "name": "ramp", "model": "../models/local.yaml",
         "duration": 2.0, "unbalance": [],
         "events": [{"time": 0.5, "name": "up", "set_speed": {"speed_rpm": 3600, "rate": 20.0}},
                    {"time": 1.0, "name": "both", "set_speed": {"speed": 300.0, "rate": 5.0},
                     "set_unbalance": []}]}
    path = tmp_path / "scenarios" / "ramp.yaml"
    path.write_text(yaml.safe_dump(s))
    sc = load_scenario(path, paths.resolve_model)
    assert sc.model == str((tmp_path / "models" / "local.yaml").resolve())
    assert sc.unbalance == ()
    assert sc.events[0].set_speed == (pytest.approx(120 * math.pi), 20.0)
    assert sc.events[0].set_unbalance is None
    assert sc.events[1].set_speed == (300.0, 5.0) and sc.events[1].set_unbalance == ()
    generic = scenario_from_dict({"format": "rotor_sim_ros/scenario/1", "name": "any",
                                  "duration": 1.0}, resolve_model=paths.resolve_model)
    assert generic.model is None and generic.events == () and generic.unbalance is None


def test_scenario_speed_target_is_checked_against_turbulence_range():
    m = load_model(model_path("compressor8_tpb"))
    b = m.supports[0].tilting_pad
    re_speed = RE_MAX * b.viscosity / (b.density * b.radius * 2 * b.pad_clearance)
    s = {"format": "rotor_sim_ros/scenario/1", "name": "overspeed", "model": "compressor8_tpb",
         "duration": 1.0,
         "events": [{"time": 0.1, "name": "ok", "set_speed": {"speed": 0.99 * re_speed,
                                                               "rate": 100.0}},
                    {"time": 0.2, "name": "too_fast", "set_speed": {"speed": 1.01 * re_speed,
                                                                     "rate": 100.0}}]}
    with pytest.raises(ModelFileError, match=r"events\[1\]\.set_speed: .*must be < 100000"):
        scenario_from_dict(s, "overspeed.yaml", resolve_model=paths.resolve_model)
    check_speed(m, 0.99 * re_speed, "parameter", "speed")  # the live node's check
    with pytest.raises(ModelFileError, match=r"^parameter: speed: .*must be < 100000"):
        check_speed(m, 1.01 * re_speed, "parameter", "speed")


# -- bad files ----------------------------------------------------------------------------------

def _walk(d, path: str):
    """Parent container and last key of a dotted/indexed field path."""
    keys = [int(k) if k.isdigit() else k for k in re.findall(r"[^.\[\]]+", path)]
    for k in keys[:-1]:
        d = d[k]
    return d, keys[-1]


def setv(path: str, value):
    def apply(d):
        parent, key = _walk(d, path)
        parent[key] = value
    return apply


def delete(path: str):
    def apply(d):
        parent, key = _walk(d, path)
        del parent[key]
    return apply


def both(*fns):
    def apply(d):
        for f in fns:
            f(d)
    return apply


def add_damper(d):
    d["supports"][0]["damper"] = {"diameter": 0.08, "length": 0.02, "clearance": 1e-4,
                                  "viscosity": 0.04, "housing_mass": 2.0}


def rename_key(path: str, new: str):
    def apply(d):
        parent, key = _walk(d, path)
        parent[new] = parent.pop(key)
    return apply


MODEL_CASES = [
    ("missing_field", "jeffcott", delete("supports[0].bearing.pad_clearance"),
     ["supports[0].bearing.pad_clearance: missing required field", "> 0", "m"]),
    ("missing_section", "jeffcott", delete("operating"),
     ["operating: missing required field", "speed"]),
    ("negative_clearance", "jeffcott", setv("supports[0].bearing.pad_clearance", -1e-4),
     ["supports[0].bearing.pad_clearance = -0.0001: must be > 0 (Cp, m)"]),
    ("unknown_key", "jeffcott", rename_key("supports[0].bearing.pad_clearance", "pad_clearence"),
     ["supports[0].bearing: unknown key 'pad_clearence', did you mean 'pad_clearance'?",
      "(allowed: diameter, length, pad_clearance,"]),
    ("unknown_top_key", "jeffcott", setv("solver", "rk4"),
     ["unknown key 'solver'", "allowed: format, name"]),
    ("node_out_of_range", "jeffcott", setv("supports[1].node", 9),
     ["supports[1].node = 9: must be a node index in 0..8"]),
    ("disk_node_out_of_range", "jeffcott", setv("rotor.disks[0].node", -1),
     ["rotor.disks[0].node = -1: must be a node index in 0..8"]),
    ("elements_nodes_mismatch", "jeffcott", lambda d: d["rotor"]["elements"].pop(),
     ["rotor.elements: has 7 entries: must have len(nodes_z) - 1 = 8"]),
    ("nodes_not_increasing", "jeffcott", setv("rotor.nodes_z[3]", 0.1),
     ["rotor.nodes_z[3] = 0.1: must be > nodes_z[2] = 0.2 (m)"]),
    ("inner_diameter_too_big", "jeffcott", setv("rotor.elements[2].id", 0.05),
     ["rotor.elements[2].id = 0.05: must be in [0, 0.04) (m)"]),
    ("bad_cavitation", "jeffcott", setv("supports[0].bearing.cavitation", "half"),
     ["supports[0].bearing.cavitation = 'half': must be one of reynolds, gumbel, none"]),
    ("bad_pivot_force", "jeffcott", setv("supports[0].bearing.pivot_force", "radial"),
     ["pivot_force = 'radial': must be one of printed, projected"]),
    ("preload_and_bearing_clearance", "jeffcott", setv("supports[0].bearing.preload", 0.2),
     ["supports[0].bearing: give either 'bearing_clearance' or 'preload', not both"]),
    ("bearing_clearance_above_pad_clearance", "jeffcott",
     setv("supports[0].bearing.bearing_clearance", 6e-5),
     ["bearing_clearance = 6e-05: must be in (0, 5e-05] (Cb, m"]),
    ("preload_out_of_range", "jeffcott",
     both(delete("supports[0].bearing.bearing_clearance"),
          setv("supports[0].bearing.preload", 1.0)),
     ["supports[0].bearing.preload = 1.0: must be in [0, 1)"]),
    ("damper_on_linear_support", "jeffcott_linear", add_damper,
     ["supports[0].damper: a squeeze-film damper", "only allowed on a support of type "
                                                   "tilting_pad"]),
    ("coefficients_on_tpb", "jeffcott", setv("supports[0].coefficients", {"kxx": 1e7}),
     ["supports[0].coefficients: only allowed on a support of type linear"]),
    ("duplicate_support_node", "jeffcott", setv("supports[1].node", 0),
     ["supports[1].node = 0: must be unique: support node already used by supports[0].node"]),
    ("duplicate_support_name", "jeffcott", setv("supports[1].name", "left"),
     ["supports[1].name = 'left': must be unique"]),
    ("non_ros_model_name", "jeffcott", setv("name", "Jeffcott-1"),
     ["name = 'Jeffcott-1': must be a ROS name token", "[a-z][a-z0-9_]*"]),
    ("non_ros_disk_name", "jeffcott", setv("rotor.disks[0].name", "2nd"),
     ["rotor.disks[0].name = '2nd': must be a ROS name token"]),
    ("bad_format_tag", "jeffcott", setv("format", "rotor_sim_ros/model/2"),
     ["format = 'rotor_sim_ros/model/2': must be 'rotor_sim_ros/model/1'"]),
    ("offset_out_of_range", "jeffcott", setv("supports[0].bearing.pads.offset", 1.0),
     ["supports[0].bearing.pads.offset = 1.0: must be in (0, 1)",
      "fraction of the arc from the leading edge"]),
    ("per_pad_list_length", "jeffcott", setv("supports[0].bearing.pads.offset", [0.5, 0.5]),
     ["supports[0].bearing.pads.offset = [0.5, 0.5]: must have one entry per pad (4"]),
    ("overlapping_pads", "jeffcott", setv("supports[0].bearing.pads.arc_deg", 100),
     ["supports[0].bearing.pads: pads 1 and 2 overlap", "sum of arcs <= 360°"]),
    ("pivots_not_increasing", "jeffcott",
     setv("supports[0].bearing.pads.pivot_angles_deg", [45, 315, 135, 225]),
     ["pivot_angles_deg[2] = 135: must be > pivot_angles_deg[1] = 315 (deg)",
      "strictly increasing, each in [0, 360)"]),
    ("turbulence_reynolds_too_high", "jeffcott",
     both(setv("supports[0].bearing.turbulence", True),
          setv("supports[0].bearing.viscosity", 1e-6)),
     ["supports[0].bearing: film Reynolds number ρ R Ω h / μ at h = 2·Cp",
      f"must be < {RE_MAX:g}"]),
    ("string_for_number", "jeffcott", setv("supports[0].bearing.length", "twenty mm"),
     ["supports[0].bearing.length = 'twenty mm': must be a number > 0 (m)"]),
    ("bool_for_number", "jeffcott", setv("supports[0].bearing.viscosity", True),
     ["supports[0].bearing.viscosity = True: must be a number > 0 (Pa·s)"]),
    ("float_for_integer", "jeffcott", setv("supports[0].bearing.n_elements", 16.5),
     ["supports[0].bearing.n_elements = 16.5: must be an integer >= 4"]),
    ("too_few_pad_elements", "jeffcott", setv("supports[0].bearing.n_elements", 3),
     ["supports[0].bearing.n_elements = 3: must be >= 4 (finite elements per pad)"]),
    ("too_few_damper_elements", "compressor8_tpb_sfd", setv("supports[0].damper.n_elements", 6),
     ["supports[0].damper.n_elements = 6: must be >= 8"]),
    ("damper_smaller_than_bearing", "compressor8_tpb_sfd",
     setv("supports[1].damper.diameter", 0.1),
     ["supports[1].damper.diameter = 0.1: must be > 0.1524 (m; the bearing diameter"]),
    ("pad_mass_disagrees_with_geometry", "jeffcott", setv("supports[0].bearing.pads.mass", 0.05),
     ["supports[0].bearing.pads.mass = 0.05: must agree within 0.1%", "pad_mass_properties"]),
    ("mass_without_inertia", "jeffcott",
     both(delete("supports[0].bearing.pads.inertia"), delete("supports[0].bearing.pads.geometry")),
     ["supports[0].bearing.pads.inertia: missing required field", "given together"]),
    ("speed_twice", "jeffcott", setv("operating.speed", 300.0),
     ["operating: give either 'speed' or 'speed_rpm', not both"]),
    ("negative_gravity", "jeffcott", setv("operating.gravity", -9.8),
     ["operating.gravity = -9.8: must be >= 0 (m/s², along −y)"]),
    ("disk_polar_inertia", "jeffcott", setv("rotor.disks[0].Ip", 0.2),
     ["rotor.disks[0].Ip = 0.2: must be <= 2·Id"]),
    ("shear_modulus_too_small", "jeffcott", setv("rotor.material.G", 5e10),
     ["rotor.material.G = 50000000000.0: must give a Poisson ratio", "G >= E/3"]),
    ("bad_shear_coefficient", "jeffcott", setv("rotor.shear_coefficient", "timoshenko"),
     ["rotor.shear_coefficient = 'timoshenko': must be 'cowper' or a number in (0, 1]"]),
    ("bad_damping_kind", "jeffcott", setv("rotor.damping", {"kind": "viscous"}),
     ["rotor.damping.kind = 'viscous': must be one of none, rayleigh, modal"]),
    ("modal_zeta_range", "jeffcott", setv("rotor.damping", {"kind": "modal", "zeta": 1.0}),
     ["rotor.damping.zeta = 1.0: must be in [0, 1)"]),
    ("record_node_out_of_range", "jeffcott", setv("outputs.record_nodes", [4, 12]),
     ["outputs.record_nodes[1] = 12: must be a node index in 0..8"]),
    ("dt_too_large", "jeffcott", setv("integration.dt", 0.01),
     ["integration.dt = 0.01: must be in (0, 0.001] (s)"]),
    ("negative_unbalance", "jeffcott", setv("unbalance[0].magnitude", -1e-4),
     ["unbalance[0].magnitude = -0.0001: must be >= 0 (kg·m)"]),
    ("housing_probe_without_damper", "jeffcott",
     setv("probes", [{"name": "hx", "node": 0, "angle_deg": 45, "mount": "housing"}]),
     ["probes[0].mount = 'housing': needs a support with a squeeze-film damper at node 0"]),
    ("linear_negative_stiffness", "jeffcott_linear",
     setv("supports[1].coefficients", {"kxx": -1.0, "kyy": 1e7}),
     ["supports[1].coefficients.kxx = -1.0: must be > 0 (N/m)"]),
    ("list_expected", "jeffcott", setv("supports", {"name": "left"}),
     ["supports = {'name': 'left'}: must be a list of supports"]),
]


def refusal(tmp_path: Path, d: dict) -> tuple[Path, str]:
    """Write model file ``d`` and return its path and the message loading it is refused with."""
    path = tmp_path / "bad_model.yaml"
    path.write_text(yaml.safe_dump(d, allow_unicode=True, sort_keys=False))
    with pytest.raises(ModelFileError) as err:
        load_model(path)
    return path, str(err.value)


@pytest.mark.parametrize("case", MODEL_CASES, ids=[c[0] for c in MODEL_CASES])
def test_bad_model_file(tmp_path, case):
    _, base, mutate, expected = case
    d = raw(model_path(base))
    mutate(d)
    path, message = refusal(tmp_path, d)
    assert message.startswith(f"{path}: ")
    for part in expected:
        assert part in message


def scenario_dict(**changes) -> dict:
    s = {"format": "rotor_sim_ros/scenario/1", "name": "step", "model": "jeffcott",
         "duration": 1.0,
         "events": [{"time": 0.5, "name": "step",
                     "set_unbalance": [{"node": 4, "magnitude": 8e-4, "phase_deg": 0.0}]}]}
    s.update(changes)
    return s


SCENARIO_CASES = [
    ("event_unbalance_unknown_node",
     scenario_dict(events=[{"time": 0.5, "name": "step",
                            "set_unbalance": [{"node": 99, "magnitude": 1e-3}]}]),
     ["events[0].set_unbalance[0].node = 99: must be a node index in 0..8 of model 'jeffcott'"]),
    ("initial_unbalance_unknown_node", scenario_dict(unbalance=[{"node": 9, "magnitude": 1e-3}]),
     ["unbalance[0].node = 9: must be a node index in 0..8"]),
    ("events_out_of_order",
     scenario_dict(events=[{"time": 0.5, "name": "a", "set_unbalance": []},
                           {"time": 0.2, "name": "b", "set_unbalance": []}]),
     ["events[1].time = 0.2: must be >= the previous event's time 0.5 (s)"]),
    ("event_without_action", scenario_dict(events=[{"time": 0.5, "name": "noop"}]),
     ["events[0]: an event needs set_unbalance", "set_speed"]),
    ("negative_rate",
     scenario_dict(events=[{"time": 0.5, "name": "s", "set_speed": {"speed": 100, "rate": -1}}]),
     ["events[0].set_speed.rate = -1: must be > 0 (rad/s²)"]),
    ("negative_duration", scenario_dict(duration=-1.0),
     ["duration = -1.0: must be > 0 (s)"]),
    ("unknown_model", scenario_dict(model="no_such_model"),
     ["model = 'no_such_model':", "available: compressor8_tpb, compressor8_tpb_sfd, jeffcott"]),
    ("bad_scenario_format", scenario_dict(format="rotor_sim_ros/model/1"),
     ["format = 'rotor_sim_ros/model/1': must be 'rotor_sim_ros/scenario/1'"]),
    ("unknown_event_key",
     scenario_dict(events=[{"time": 0.5, "name": "s", "set_unbalnce": []}]),
     ["events[0]: unknown key 'set_unbalnce', did you mean 'set_unbalance'?"]),
]


@pytest.mark.parametrize("case", SCENARIO_CASES, ids=[c[0] for c in SCENARIO_CASES])
def test_bad_scenario_file(tmp_path, case):
    _, d, expected = case
    path = tmp_path / "bad_scenario.yaml"
    path.write_text(yaml.safe_dump(d, allow_unicode=True, sort_keys=False))
    with pytest.raises(ModelFileError) as err:
        load_scenario(path, paths.resolve_model)
    message = str(err.value)
    assert message.startswith(f"{path}: ")
    for part in expected:
        assert part in message


@pytest.mark.parametrize("text, expected", [
    ("format: rotor_sim_ros/model/1\nname: [unclosed\n", "YAML error at line 3, column 1"),
    ("format: rotor_sim_ros/model/1\nname: a\nname: b\n",
     "YAML error at line 3, column 1: duplicate key 'name'"),
    ("- just\n- a list\n", "the content (list) must be a mapping with keys format, name"),
    ("", "the file is empty (no YAML content); it must be a mapping with keys format, name"),
    ("# only a comment\n", "the file is empty"),
])
def test_unreadable_yaml(tmp_path, text, expected):
    path = tmp_path / "broken.yaml"
    path.write_text(text)
    with pytest.raises(ModelFileError) as err:
        load_model(path)
    assert str(err.value).startswith(f"{path}: ") and expected in str(err.value)


def test_missing_file(tmp_path):
    with pytest.raises(ModelFileError, match="cannot read the file"):
        load_model(tmp_path / "nothing.yaml")


def test_dict_source_named_in_errors():
    with pytest.raises(ModelFileError, match=r"^<dict>: name: missing required field"):
        model_from_dict({"format": "rotor_sim_ros/model/1"})


# -- paths --------------------------------------------------------------------------------------

def test_scenario_model_names_go_through_the_callers_resolver():
    asked = []

    def resolve(name: str) -> Path:
        asked.append(name)
        return model_path("jeffcott")

    s = scenario_from_dict({"format": "rotor_sim_ros/scenario/1", "name": "mine",
                            "model": "my_machine", "duration": 1.0}, resolve_model=resolve)
    assert asked == ["my_machine"] and s.model == str(model_path("jeffcott").resolve())


def core_imports(top_level: bool) -> dict[str, set[str]]:
    """Each module of rotor_sim_ros.core and the modules (dotted, absolute) it imports.

    ``top_level``: only the imports run when the module is imported (not those in functions).
    """
    core = Path(rotor_sim_ros.__file__).resolve().parent / "core"
    graph = {}
    for f in core.glob("*.py"):
        tree = ast.parse(f.read_text(encoding="utf-8"))
        deps = set()
        for node in tree.body if top_level else ast.walk(tree):
            if isinstance(node, ast.Import):
                deps.update(a.name for a in node.names)
            elif isinstance(node, ast.ImportFrom):
                base = ["rotor_sim_ros", "core"][:2 - node.level + 1] if node.level else []
                module = ".".join(base + ([node.module] if node.module else []))
                deps.update([module] if node.module else [f"{module}.{a.name}" for a in node.names])
        graph[f"rotor_sim_ros.core.{f.stem}"] = deps
    return graph


def test_core_leaves_name_resolution_to_callers_and_has_no_import_cycle():
    assert not [m for m, deps in core_imports(False).items() if "rotor_sim_ros.paths" in deps]
    graph = core_imports(True)
    done: set[str] = set()

    def visit(module: str, chain: tuple[str, ...]) -> None:
        assert module not in chain, f"import cycle: {' -> '.join(chain + (module,))}"
        if module in done:
            return
        for dep in graph[module] & graph.keys():
            visit(dep, chain + (module,))
        done.add(module)

    for module in graph:
        visit(module, ())


def test_resolve_by_bare_name():
    config = paths.config_dir()
    assert paths.resolve_model("jeffcott") == (config / "models" / "jeffcott.yaml").resolve()
    assert paths.resolve_model("jeffcott.yaml") == paths.resolve_model("jeffcott")
    assert paths.resolve_scenario("case1_16x") == (config / "scenarios" /
                                                   "case1_16x.yaml").resolve()
    assert paths.available("models") == MODELS
    assert paths.available("scenarios") == SCENARIOS


def test_resolve_by_path(tmp_path, monkeypatch):
    target = tmp_path / "mine.yaml"
    shutil.copy(model_path("jeffcott"), target)
    assert paths.resolve_model(target) == target.resolve()
    assert paths.resolve_model(str(target)) == target.resolve()
    monkeypatch.chdir(tmp_path)
    assert paths.resolve_model("mine.yaml") == target.resolve()
    assert paths.resolve_model("./mine.yaml") == target.resolve()
    assert load_model(paths.resolve_model("mine.yaml")).name == "jeffcott"


def test_resolve_unknown_name_lists_what_is_available():
    with pytest.raises(FileNotFoundError) as err:
        paths.resolve_model("compresor8_tpb")
    message = str(err.value)
    assert "model 'compresor8_tpb' not found" in message
    assert "available: " + ", ".join(MODELS) in message
    with pytest.raises(FileNotFoundError, match="available: api_baseline, case1_16x"):
        paths.resolve_scenario("case3")
    with pytest.raises(FileNotFoundError, match="not an existing file"):
        paths.resolve_model("some/dir/jeffcott.yaml")


def test_config_dir_order(tmp_path, monkeypatch):
    monkeypatch.delenv("AMENT_PREFIX_PATH", raising=False)
    monkeypatch.setattr(paths.sys, "prefix", str(tmp_path / "venv"))
    assert paths.config_dir() == SOURCE_CONFIG
    prefix_config = tmp_path / "venv" / "share" / "rotor_sim_ros" / "config"
    prefix_config.mkdir(parents=True)
    assert paths.config_dir() == prefix_config
    ament = tmp_path / "install"
    (ament / "share" / "ament_index" / "resource_index" / "packages").mkdir(parents=True)
    (ament / "share" / "ament_index" / "resource_index" / "packages" / "rotor_sim_ros").touch()
    (ament / "share" / "rotor_sim_ros" / "config").mkdir(parents=True)
    monkeypatch.setenv("AMENT_PREFIX_PATH", str(ament))
    assert paths.config_dir() == ament / "share" / "rotor_sim_ros" / "config"
