<?xml version="1.0" encoding="UTF-8"?>
<!--
  Fast DDS transports of the rotor_sim_ros nodes (docs/topics.md, "Transport"): Fast DDS's
  builtin pair, shared memory for processes on this host and UDPv4 for other hosts, with a
  larger shared-memory segment.  One chunk of every data topic is about 600 KB (pads alone
  410 KB at the defaults), more than the default 512 KB segment: a full segment makes the
  writer fall back on reliable repairs, and chunks then arrive seconds late.
  The nodes use this file only when FASTRTPS_DEFAULT_PROFILES_FILE, FASTDDS_DEFAULT_PROFILES_FILE
  and FASTDDS_BUILTIN_TRANSPORTS are unset and the working directory has no default profile.
-->
<profiles xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
    <transport_descriptors>
        <transport_descriptor>
            <transport_id>rotor_sim_shm</transport_id>
            <type>SHM</type>
            <segment_size>8388608</segment_size>
        </transport_descriptor>
        <transport_descriptor>
            <transport_id>rotor_sim_udp</transport_id>
            <type>UDPv4</type>
        </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="rotor_sim_ros" is_default_profile="true">
        <rtps>
            <userTransports>
                <transport_id>rotor_sim_shm</transport_id>
                <transport_id>rotor_sim_udp</transport_id>
            </userTransports>
            <useBuiltinTransports>false</useBuiltinTransports>
        </rtps>
    </participant>
</profiles>
