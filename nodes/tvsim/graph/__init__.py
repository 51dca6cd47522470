"""The ROS 2 node graph: thin rclpy nodes over the steppers, the recorder, the supervisor."""
