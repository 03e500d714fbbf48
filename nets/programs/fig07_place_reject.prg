# Fig. 7, place `place_reject` (VAL lines 6-9): put the part into the reject bin.
APPRO reject_bin 50
MOVES reject_bin
OPEN
DEPART 50
