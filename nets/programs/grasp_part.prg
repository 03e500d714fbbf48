# Sequence program: grasp the identified part at the station (placeholder syntax until the
# robot-language issue defines it: one unit command a line, positions named in station.pos).
APPRO part 50
MOVES part
GRASP
DEPART 50
