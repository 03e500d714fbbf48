# Fig. 7, place `place_good` (VAL lines 10-13): put the part into the good bin.
APPRO good_bin 50
MOVES good_bin
OPEN
DEPART 50
