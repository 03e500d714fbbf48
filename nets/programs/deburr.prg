# Sequence program: deburr the edge: approach it, run along it on straight lines (via its middle), back off.
FRAME edge_mid = edge * TRANS(100, 0, 0, 0, 0, 0)
APPRO edge 30
SPEED 20
MOVES edge_mid
MOVES edge_end
DEPART 30
