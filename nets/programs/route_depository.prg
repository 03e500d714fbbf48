# Sequence program of the mobile robot: go to the depository (placeholder syntax).
GOAL depository
SUBGOALS auto
STOP depository
