"""rotor_sim_ros: simulated machinery vibration for ROS 2.

Subpackages: :mod:`.core` (the ROS-free physics: shaft, bearings, dampers, system, integrators,
model files), :mod:`.monitoring` (ROS-free spectra and condition-monitoring vectors),
:mod:`.messages` (standard-message packing), :mod:`.nodes` (the ROS 2 nodes) and :mod:`.tools`
(offline command line: bags, plots, modes).
"""

__version__ = "0.1.0"
