# Sequence program of the mobile robot: back to its home position (placeholder syntax).
GOAL home
SUBGOALS auto
STOP home
