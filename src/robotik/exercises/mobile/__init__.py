"""Exercises of the chapter Mobile robots."""
