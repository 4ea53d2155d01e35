"""ROS 2 nodes of rotor_sim_ros (wiring only: parameters, monitoring/physics objects, topics)."""
