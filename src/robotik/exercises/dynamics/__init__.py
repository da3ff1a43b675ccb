"""Exercises of the chapter Robot dynamics."""
