"""rosbag2-compatible MCAP bags: writing (recorder) and reading (analysis, tests). No ROS import."""
