"""The task: the functions a student fills in."""
