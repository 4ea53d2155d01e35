"""Probe and keyphasor signals as a monitoring rack sees them (ROS-free post-processing).

:mod:`.rack` turns the published probe displacements and the keyphasor angle into gap voltages
(target runout, transfer and saturation, noise, ADC quantisation) and the keyphasor's notch
pulse; the settings are the model file's (:mod:`rotor_sim_ros.core.transducer`).
"""

from .rack import Rack, api670_runout_limit

__all__ = ["Rack", "api670_runout_limit"]
