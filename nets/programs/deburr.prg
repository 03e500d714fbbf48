# Sequence program: deburr the edge (placeholder syntax).
APPRO edge 30
MOVES edge_end
DEPART 30
