"""Thin rclpy nodes: each converts ROS messages to and from ``grid``/``control`` objects."""
