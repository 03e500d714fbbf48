# Sequence program: put the grasped part on the mobile robot's tray (placeholder syntax).
APPRO mobile_tray 50
MOVES mobile_tray
RELEASE
DEPART 50
