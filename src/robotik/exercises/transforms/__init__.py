"""Exercises of the chapter Homogeneous transforms (task, solution, grader, variants)."""
