# Fig. 7, place `pick` (VAL lines 1-4): take the part from the feeder and lift it before the camera.
APPRO feeder 50
MOVES feeder
GRASP 20
DEPART 50
