"""upfc_ros: a power grid with a UPFC simulated as a ROS 2 node graph.

Subpackages: ``grid`` (numerics, no ROS), ``control`` (controllers as plain classes,
no ROS), ``nodes`` (thin rclpy nodes), ``bag`` (MCAP recording, replay, analysis).
Importing this package imports nothing else, so that ``grid`` and ``control`` stay
usable without ROS.
"""

__version__ = '0.1.0'
