# Sequence program: put the grasped part on the mobile robot's tray (the arm only releases onto it).
SPEED 100
CONTINUE             # the lift turns into the transfer without stopping
DEPARTS 20
APPRO mobile_tray 40
STOP
SPEED 30
RELEASE 60           # move down until the part touches the tray (slippage rises inversely), then open
DEPARTS 60
