"""Exercises of the chapter Kalman filter."""
