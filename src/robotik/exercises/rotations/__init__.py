"""Exercises of the chapter Rotations (task, solution, grader and variants)."""
