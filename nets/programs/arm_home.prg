# Sequence program: the arm back to its home position.
DEPARTS 30
SPEED 100
MOVE home
OPEN
