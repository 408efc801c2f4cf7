"""Pure numpy/Python load model (no rclpy): kinematics, dynamics, wheel loads, alarm."""
