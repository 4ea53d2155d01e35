"""Packing of the suite's data into standard ROS 2 messages (see ``docs/topics.md``).

Only standard interfaces are used: data chunks travel as ``std_msgs/Float64MultiArray`` with a
fixed header in the layout's ``data_offset`` padding, and each data topic has a latched
``std_msgs/String`` companion (``<topic>/info``) with the JSON description of its channels.
"""
