"""The ROS 2 layer: nodes, message conversion, QoS, parameters, health. Importing this
package alone does not import rclpy (the CLI reads EXECUTORS without it)."""

EXECUTORS = ("events", "single")
