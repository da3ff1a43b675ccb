"""Exercises of the chapter DH parameters and forward kinematics."""
