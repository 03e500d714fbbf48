# Sequence program: drill the housing (the spindle is the machine's; the arm feeds the tool).
APPRO hole 30
SPEED 10
MOVES hole
DELAY 1.5
DEPARTS 30
