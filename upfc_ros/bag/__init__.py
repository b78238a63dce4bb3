"""Recording runs to rosbag2/MCAP bags, reading them back, metrics and plots."""
