"""Thin rclpy nodes around the core chain, one node per module."""
