"""Exercises of the chapter Parallel robots."""
