"""The Fast DDS transport profile the node executables apply (``rotor_sim_ros/nodes/transport.py``,
``docs/topics.md``, "Transport"): when it applies, that a user's configuration wins, what the
file holds, and that a simulator using it maps the large segment and still serves a subscriber
that can only use UDP (as one on another host)."""

import sys
import textwrap
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from rotor_sim_ros.nodes.transport import (
    DEFAULT_PROFILE_FILES,
    PROFILE,
    PROFILE_VARIABLES,
    USER_SETTINGS,
    use_package_transport_profile,
)

NS = "{http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles}"
UDP_ONLY = """<?xml version="1.0"?>
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <transport_descriptors><transport_descriptor>
    <transport_id>udp</transport_id><type>UDPv4</type>
  </transport_descriptor></transport_descriptors>
  <participant profile_name="udp_only" is_default_profile="true"><rtps>
    <userTransports><transport_id>udp</transport_id></userTransports>
    <useBuiltinTransports>false</useBuiltinTransports>
  </rtps></participant>
</profiles>
"""
# a subscriber of pads (410 KB chunks, fragmented over UDP): prints once 5 contiguous chunks came
UDP_SUBSCRIBER = textwrap.dedent("""
    import rclpy
    from rclpy.executors import ExternalShutdownException
    from std_msgs.msg import Float64MultiArray
    from rotor_sim_ros.messages.qos import reliable
    from rotor_sim_ros.messages.waveform import unpack_waveform
    rclpy.init()
    node = rclpy.create_node("udp_only_subscriber")
    chunks = []
    def on_pads(msg):
        chunks.append(unpack_waveform(msg))
        if len(chunks) == 5:
            ends = [c.first_index + c.data.shape[1] for c in chunks[:-1]]
            print("contiguous" if ends == [c.first_index for c in chunks[1:]] else "gap",
                  chunks[0].data.shape, flush=True)
    node.create_subscription(Float64MultiArray, "pads", on_pads, reliable(50))
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
""")


def test_the_profile_is_applied_when_fast_dds_is_not_configured(tmp_path):
    environ = {"ROS_DOMAIN_ID": "3"}
    assert use_package_transport_profile(environ, tmp_path) == PROFILE
    assert environ == {"ROS_DOMAIN_ID": "3", **dict.fromkeys(PROFILE_VARIABLES, str(PROFILE))}


@pytest.mark.parametrize("name", USER_SETTINGS)
def test_a_user_setting_wins_even_empty(tmp_path, name):
    environ = {name: ""}
    assert use_package_transport_profile(environ, tmp_path) is None
    assert environ == {name: ""}


@pytest.mark.parametrize("name", DEFAULT_PROFILE_FILES)
def test_a_default_profile_in_the_working_directory_wins(tmp_path, name):
    (tmp_path / name).write_text("<profiles/>")
    environ = {}
    assert use_package_transport_profile(environ, tmp_path) is None
    assert environ == {}


def profile_segment_size() -> int:
    """Segment size (bytes) of the profile's shared-memory transport."""
    root = ET.parse(PROFILE).getroot()
    (shm,) = [d for d in root.iter(f"{NS}transport_descriptor") if d.findtext(f"{NS}type") == "SHM"]
    return int(shm.findtext(f"{NS}segment_size"))


def test_the_profile_is_the_builtin_pair_with_a_larger_segment():
    root = ET.parse(PROFILE).getroot()
    kinds = {d.findtext(f"{NS}transport_id"): d.findtext(f"{NS}type")
             for d in root.iter(f"{NS}transport_descriptor")}
    (participant,) = root.iter(f"{NS}participant")
    assert participant.get("is_default_profile") == "true"
    rtps = participant.find(f"{NS}rtps")
    used = [t.text for t in rtps.iter(f"{NS}transport_id")]
    assert sorted(kinds[t] for t in used) == ["SHM", "UDPv4"]
    assert rtps.findtext(f"{NS}useBuiltinTransports") == "false"
    # several chunk bursts of every topic (about 600 KB at the defaults), not 512 KB
    assert profile_segment_size() >= 8 * 2**20


def mapped_segments(pid: int) -> list[int]:
    """Sizes (bytes) of the Fast DDS shared-memory segments a process maps."""
    sizes = []
    for line in Path(f"/proc/{pid}/maps").read_text().splitlines():
        fields = line.split()
        if len(fields) >= 6 and Path(fields[5]).name.startswith("fastrtps_") and \
                "port" not in fields[5]:
            start, end = (int(x, 16) for x in fields[0].split("-"))
            sizes.append(end - start)
    return sizes


@pytest.mark.ros
def test_the_simulator_maps_the_large_segment_and_serves_a_udp_only_subscriber(tmp_path):
    pytest.importorskip("rclpy")
    import rosutil

    udp_only = tmp_path / "udp_only.xml"
    udp_only.write_text(UDP_ONLY)
    with rosutil.Domain() as domain:
        env = dict(domain.env)
        for name in USER_SETTINGS:
            env.pop(name, None)
        sub_env = dict(env, FASTRTPS_DEFAULT_PROFILES_FILE=str(udp_only))
        with rosutil.NodeProcess([sys.executable, "-c", UDP_SUBSCRIBER], sub_env) as sub, \
                rosutil.NodeProcess([str(rosutil.BIN / "simulator")], env, cwd=tmp_path) as sim:
            rosutil.wait_until("5 pads chunks over UDP", lambda: "contiguous" in sub.output()
                               or "gap" in sub.output(), timeout=rosutil.FIRST_CHUNK_TIMEOUT,
                               process=sim)
            assert "contiguous (40, " in sub.output(), sub.output()
            assert max(mapped_segments(sim.pid), default=0) >= profile_segment_size(), \
                mapped_segments(sim.pid)
