"""Exercises of the chapter Velocities, Jacobians and singularities."""
