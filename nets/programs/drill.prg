# Sequence program: drill the housing (placeholder syntax).
APPRO hole 30
MOVES hole
SPINDLE on
DEPART 30
