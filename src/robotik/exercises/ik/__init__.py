"""Exercises of the chapter Inverse kinematics."""
