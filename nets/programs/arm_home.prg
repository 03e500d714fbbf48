# Sequence program: arm back to its home position (placeholder syntax).
DEPART 50
MOVE home
