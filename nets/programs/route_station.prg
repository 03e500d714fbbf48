# Sequence program of the mobile robot: go to the machining station (placeholder syntax).
GOAL station
SUBGOALS auto
STOP station
